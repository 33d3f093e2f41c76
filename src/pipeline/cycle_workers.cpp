#include "ugvwatch/pipeline/cycle_workers.hpp"

#include <cassert>
#include <exception>

namespace ugvwatch::pipeline {

namespace {
// The text of the exception being handled. Called inside a catch block; keeping the text may
// itself fail (memory), and then a fixed text stands in, so that nothing leaves a worker.
std::string current_error_text() noexcept {
  try {
    throw;
  } catch (const std::exception& e) {
    try {
      return e.what();
    } catch (...) {
    }
  } catch (...) {
  }
  return "unknown exception";
}
}  // namespace

CycleWorkers::CycleWorkers(std::size_t threads, std::size_t depth, std::size_t frame_bytes, common::Wakeup& finished)
    : finished_(finished), states_(std::max(depth, threads), State::free), stages_(threads) {
  slots_.reserve(states_.size());
  for (std::size_t i = 0; i < states_.size(); ++i) {
    auto slot = std::make_unique<CycleSlot>();
    slot->frame.pixels.reserve(frame_bytes);
    slot->scan.ranges_mm.reserve(1081);
    slot->scan.intensities.reserve(1081);
    slots_.push_back(std::move(slot));
  }
  for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this, i] { work(i); });
}

CycleWorkers::~CycleWorkers() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_cv_.notify_all();
  for (auto& t : threads_) t.join();
}

bool CycleWorkers::set_stages(const laser::LaserDetector& laser, const CameraStage* camera) {
  std::vector<Stages> made(stages_.size());
  for (auto& s : made) {
    if (camera != nullptr) {
      s.camera = camera->clone();
      if (!s.camera) return false;
    }
    s.laser = std::make_unique<laser::LaserDetector>(laser);
  }
  std::lock_guard lock(mutex_);
  assert(in_flight_ == 0);
  // The old stages go here, on the caller's thread; a clone has no threads of its own to join.
  stages_.swap(made);
  return true;
}

CycleSlot* CycleWorkers::free_slot() {
  std::lock_guard lock(mutex_);
  return in_flight_ < slots_.size() ? slots_[tail_].get() : nullptr;
}

void CycleWorkers::submit() {
  {
    std::lock_guard lock(mutex_);
    assert(in_flight_ < slots_.size() && states_[tail_] == State::free);
    states_[tail_] = State::queued;
    ++in_flight_;
    ++queued_;
  }
  tail_ = (tail_ + 1) % slots_.size();
  work_cv_.notify_one();
}

CycleSlot* CycleWorkers::finished_head() {
  std::lock_guard lock(mutex_);
  return in_flight_ > 0 && states_[head_] == State::done ? slots_[head_].get() : nullptr;
}

void CycleWorkers::release_head() {
  {
    std::lock_guard lock(mutex_);
    assert(in_flight_ > 0 && states_[head_] == State::done);
    states_[head_] = State::free;
    --in_flight_;
  }
  head_ = (head_ + 1) % slots_.size();
}

bool CycleWorkers::idle() const {
  std::lock_guard lock(mutex_);
  return in_flight_ == 0;
}

void CycleWorkers::work(std::size_t worker) {
  for (;;) {
    std::size_t index = 0;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [&] { return stopping_ || queued_ > 0; });
      if (stopping_) return;
      // Taken in the order submitted: the oldest cycle is always the next to start, so the
      // pipeline thread's in-order commit waits as little as it can.
      index = next_take_;
      next_take_ = (next_take_ + 1) % slots_.size();
      --queued_;
      states_[index] = State::running;
    }
    // The stages are this worker's alone, and set_stages() replaces them only with nothing in flight.
    detect(stages_[worker], *slots_[index]);
    {
      std::lock_guard lock(mutex_);
      states_[index] = State::done;
    }
    finished_.notify();
  }
}

void CycleWorkers::detect(Stages& stages, CycleSlot& slot) noexcept {
  slot.cycle_error.reset();
  slot.vision_error.reset();
  slot.camera_ran = false;
  slot.regions.clear();
  try {
    stages.laser->detect(slot.scan, slot.detections);
    if (slot.p_camera.capacity() < slot.detections.capacity()) slot.p_camera.reserve(slot.detections.capacity());
    slot.p_camera.assign(slot.detections.size(), std::nullopt);
  } catch (...) {
    slot.cycle_error = current_error_text();
    return;
  }
  if (!slot.has_frame || !stages.camera) return;
  slot.camera_ran = true;
  // The camera stage's boundary, as on the pipeline thread: a failure leaves the cycle laser-only.
  try {
    stages.camera->classify(slot.frame, slot.detections, slot.p_camera);
    const auto regions = stages.camera->regions();
    slot.regions.assign(regions.begin(), regions.end());
  } catch (...) {
    slot.vision_error = current_error_text();
    slot.p_camera.assign(slot.detections.size(), std::nullopt);
    slot.regions.clear();
  }
}

}  // namespace ugvwatch::pipeline
