#include "vision_stage.hpp"

#include <algorithm>
#include <cmath>

#include "ugvwatch/vision/frame_size.hpp"

namespace ugvwatch::daemon {

// What a classified region keeps for the viewer: its windows moved from the region's pixels
// into the frame's.
VisionStage::RegionResult VisionStage::region_result(const vision::ClusterVision& result) {
  VisionStage::RegionResult r{true,
                              result.roi,
                              result.visibility,
                              result.p_camera,
                              result.positive,
                              result.decision.windows,
                              result.decision.positive_windows};
  r.shown_count = std::min(result.decision.kept_count, r.shown_windows.size());
  for (std::size_t k = 0; k < r.shown_count; ++k) {
    const auto& box = result.decision.kept[k].box;
    r.shown_windows[k] = {result.roi.x + static_cast<int>(std::lround(box.x)),
                          result.roi.y + static_cast<int>(std::lround(box.y)),
                          static_cast<int>(std::lround(box.width)),
                          static_cast<int>(std::lround(box.height))};
  }
  return r;
}

VisionStage::VisionStage(std::unique_ptr<vision::VisionDetector> detector, vision::CameraGeometry calibration,
                         int extra_threads)
    : detector_(std::move(detector)),
      calibration_(std::move(calibration)),
      workspaces_(static_cast<std::size_t>(std::max(0, extra_threads)) + 1) {
  // OpenCV's thread count is process-wide, so it is not the stage's to change: ugvwatchd's main()
  // turns OpenCV's own pool off once for the process (docs/reliability.md, "Threads and global
  // state"); whoever else builds a stage keeps the setting it chose.
  for (std::size_t i = 0; i + 1 < workspaces_.size(); ++i) threads_.emplace_back([this, i] { worker(i); });
}

VisionStage::~VisionStage() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void VisionStage::run_share(std::size_t slot) {
  for (;;) {
    const auto i = next_.fetch_add(1);
    if (i >= detections_.size()) return;
    // This may run on a helper thread: nothing may leave it. The first error of a job is kept
    // for classify() to rethrow on the pipeline thread; the other clusters still run.
    try {
      auto result = active_->locate(detections_[i].cluster);
      if (!result.seen()) continue;
      const auto known = std::find_if(known_regions_.begin(), known_regions_.end(),
                                      [&](const RegionResult& r) { return r.classified && r.roi == result.roi; });
      if (known != known_regions_.end()) {
        job_regions_[i] = *known;
        p_camera_[i] = known->p_camera;
        regions_reused_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      active_->classify_region(frame_, result, workspaces_[slot]);
      job_regions_[i] = region_result(result);
      p_camera_[i] = result.p_camera;
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

const vision::VisionDetector* VisionStage::detector_for(cv::Size size) {
  if (size == detector_->camera().image_size()) return detector_.get();
  if (scaled_ && size == scaled_->camera().image_size()) return scaled_.get();
  if (refused_ && *refused_ == size) return nullptr;
  const auto verdict = vision::judge_frame_size(detector_->camera().image_size(), size);
  if (!verdict.accepted()) {
    refused_ = size;
    return nullptr;
  }
  scaled_ = detector_->with_camera(vision::CameraModel(vision::scale_calibration(calibration_, *verdict.scale), size));
  return scaled_.get();
}

void VisionStage::worker(std::size_t slot) {
  std::uint64_t seen_job = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_cv_.wait(lock, [&] { return stopping_ || job_ != seen_job; });
      if (stopping_) return;
      seen_job = job_;
    }
    run_share(slot);
    {
      std::lock_guard lock(mutex_);
      --busy_;
    }
    done_cv_.notify_one();
  }
}

void VisionStage::classify(const Frame& frame, std::span<const laser::LaserDetection> detections,
                           std::span<std::optional<double>> p_camera) {
  run(frame, detections, p_camera, nullptr);
}

void VisionStage::classify_alongside(const Frame& frame, std::span<const laser::LaserDetection> detections,
                                     std::span<std::optional<double>> p_camera,
                                     const std::function<void()>& alongside) {
  run(frame, detections, p_camera, &alongside);
}

void VisionStage::run(const Frame& frame, std::span<const laser::LaserDetection> detections,
                      std::span<std::optional<double>> p_camera, const std::function<void()>* alongside) {
  regions_.clear();
  try {
    active_ = detector_for(cv::Size(frame.width, frame.height));
  } catch (...) {
    if (alongside != nullptr) (*alongside)();
    throw;
  }
  if (active_ == nullptr) {  // a refused size: no P_camera, the cycle is laser-only
    if (alongside != nullptr) (*alongside)();
    return;
  }
  // A view of the frame's pixels: no copy.
  frame_ = cv::Mat(frame.height, frame.width, CV_8UC1, const_cast<std::uint8_t*>(frame.pixels.data()),
                   static_cast<std::size_t>(frame.stride));
  detections_ = detections;
  p_camera_ = p_camera;
  next_ = 0;
  const FrameIdentity identity{frame.seq, frame.host_ns, active_};
  if (known_frame_ != identity) known_regions_.clear();
  known_frame_ = identity;
  job_regions_.assign(detections.size(), RegionResult{});
  // With work of its own to do first, the calling thread leaves even a single cluster to a helper.
  const bool parallel = !threads_.empty() && detections.size() > (alongside != nullptr ? 0 : 1);
  if (parallel) {
    {
      std::lock_guard lock(mutex_);
      busy_ = threads_.size();
      ++job_;
    }
    start_cv_.notify_all();
  }
  // The helpers hold views of this call's detections: whatever alongside() does, they are waited for.
  std::exception_ptr alongside_error;
  if (alongside != nullptr) {
    try {
      (*alongside)();
    } catch (...) {
      alongside_error = std::current_exception();
    }
  }
  run_share(workspaces_.size() - 1);
  if (parallel) {
    std::unique_lock lock(mutex_);
    done_cv_.wait(lock, [&] { return busy_ == 0; });
  }
  std::exception_ptr error;
  {
    std::lock_guard lock(mutex_);
    error = alongside_error ? alongside_error : std::exchange(error_, nullptr);
    error_ = nullptr;
  }
  if (!error) {
    regions_.resize(job_regions_.size());
    for (std::size_t i = 0; i < job_regions_.size(); ++i) {
      const auto& r = job_regions_[i];
      auto& out = regions_[i];
      out = {r.classified, r.roi.x,    r.roi.y,   r.roi.width,
             r.roi.height, r.positive, r.windows, r.positive_windows};
      out.shown_windows = r.shown_windows;
      out.shown_count = r.shown_count;
    }
  }
  // This scan's regions are what the next scan on the same frame can reuse (a swap: no copy, and
  // both vectors keep their storage).
  std::swap(known_regions_, job_regions_);
  if (error) {
    known_frame_.reset();
    std::rethrow_exception(error);
  }
}

}  // namespace ugvwatch::daemon
