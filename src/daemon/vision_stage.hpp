// The camera half of a cycle on the vision module: each laser cluster is projected into the
// frame and classified (fixed window or adaptive pyramid). The clusters of a scan are spread over
// the pipeline thread and `extra_threads` helpers, each with its own workspace.
//
// Frames of another size than the calibration's follow the rule of ugvwatch/vision/frame_size.hpp
// (docs/cameras.md): an integer binning is classified with the intrinsics scaled, any other size
// is not classified (the cycle is laser-only). An exception of the vision module on a helper
// thread is caught there and rethrown from classify() on the pipeline thread, whose boundary turns
// it into a laser-only cycle (docs/reliability.md): it never reaches std::terminate.
//
// The stage's parallelism is its own helpers; it leaves OpenCV's process-wide thread count alone.
//
// Four 40 Hz scans come for every three 30 fps frames, so one frame in three is paired with two
// consecutive scans (when the pairing tolerance, half of camera.fps's period, allows). The second
// time, a cluster whose region is the same pixel rectangle as one of the first time (anything
// standing still, or moving less than the rounding of a pixel) takes that result instead of
// classifying the region again. The result is a function of the frame's pixels and the rectangle
// alone (VisionDetector::classify_region), so this changes no output and no determinism.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "ugvwatch/pipeline/cycle.hpp"
#include "ugvwatch/vision/vision_detector.hpp"

namespace ugvwatch::daemon {

class VisionStage final : public pipeline::CameraStage {
 public:
  // `detector` is for frames of the calibration's size; `calibration` is what it was made from.
  VisionStage(std::unique_ptr<vision::VisionDetector> detector, vision::CameraGeometry calibration,
              int extra_threads);
  ~VisionStage() override;
  VisionStage(const VisionStage&) = delete;
  VisionStage& operator=(const VisionStage&) = delete;

  void classify(const Frame& frame, std::span<const laser::LaserDetection> detections,
                std::span<std::optional<double>> p_camera) override;
  // The helpers start on the clusters while the calling thread runs `alongside`, then it joins them.
  void classify_alongside(const Frame& frame, std::span<const laser::LaserDetection> detections,
                          std::span<std::optional<double>> p_camera,
                          const std::function<void()>& alongside) override;

  // The regions of the last classify(), for viewers (pipeline::CycleResult::regions).
  [[nodiscard]] std::span<const pipeline::CameraRegion> regions() const override { return regions_; }

  // Regions whose result was taken from the previous scan on the same frame, since construction.
  [[nodiscard]] std::uint64_t regions_reused() const { return regions_reused_; }

 private:
  void run(const Frame& frame, std::span<const laser::LaserDetection> detections,
           std::span<std::optional<double>> p_camera, const std::function<void()>* alongside);
  void worker(std::size_t slot);
  void run_share(std::size_t slot);
  // The detector for frames of `size`, or nullptr when that size is refused.
  const vision::VisionDetector* detector_for(cv::Size size);

  std::unique_ptr<vision::VisionDetector> detector_;
  vision::CameraGeometry calibration_;
  std::unique_ptr<vision::VisionDetector> scaled_;  // for the last accepted size other than detector_'s
  std::optional<cv::Size> refused_;                 // the last refused size (pipeline thread only)
  const vision::VisionDetector* active_ = nullptr;  // the current job's detector
  std::vector<vision::RoiWorkspace> workspaces_;  // one per thread, the pipeline thread's last
  std::vector<std::thread> threads_;

  // The job of the current cycle, shared by the threads: clusters are taken by index.
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  std::uint64_t job_ = 0;
  std::size_t busy_ = 0;
  bool stopping_ = false;
  cv::Mat frame_;
  std::span<const laser::LaserDetection> detections_;
  std::span<std::optional<double>> p_camera_;
  std::atomic<std::size_t> next_{0};

  // The regions classified on the frame of the previous call: read-only while a job runs.
  struct FrameIdentity {
    std::uint64_t seq = 0;
    std::int64_t host_ns = 0;
    const vision::VisionDetector* detector = nullptr;
    friend bool operator==(const FrameIdentity&, const FrameIdentity&) = default;
  };
  struct RegionResult {
    bool classified = false;  // false: the cluster was not seen, or its region not classified
    cv::Rect roi;
    vision::Visibility visibility = vision::Visibility::behind_camera;
    std::optional<double> p_camera;
    bool positive = false;
    int windows = 0;
    int positive_windows = 0;
    std::array<pipeline::CameraRegion::Box, pipeline::CameraRegion::kShownWindows> shown_windows{};
    std::size_t shown_count = 0;
  };
  static RegionResult region_result(const vision::ClusterVision& result);
  std::optional<FrameIdentity> known_frame_;
  std::vector<RegionResult> known_regions_;
  std::vector<RegionResult> job_regions_;  // slot i written by whichever thread takes cluster i
  std::atomic<std::uint64_t> regions_reused_{0};
  std::vector<pipeline::CameraRegion> regions_;  // of the last job that succeeded
  std::exception_ptr error_;  // the first exception of the current job, guarded by mutex_
};

}  // namespace ugvwatch::daemon
