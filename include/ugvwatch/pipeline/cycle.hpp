// What one processing cycle (one laser scan, with or without its camera frame) produces.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "ugvwatch/frame.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::pipeline {

struct ClusterResult {
  std::size_t index = 0;  // cluster index in the scan (by bearing)
  double x = 0.0;         // REP-103 laser frame, metres
  double y = 0.0;
  double range_m = 0.0;
  double bearing_rad = 0.0;
  double p_laser = 0.0;
  std::optional<double> p_camera;  // nullopt: the camera did not see it
  double p = 0.0;                  // fused
  bool human = false;              // p >= threshold (laser_threshold without p_camera)
  bool in_zone = false;            // inside the alarm zone
};

// Where the camera stage looked for one cluster, for a viewer (docs/view.md). Pixels of the
// frame; the region may extend past the image.
struct CameraRegion {
  bool classified = false;  // false: the cluster was not seen, or its region not classified
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  bool positive = false;     // the vision module's class for the region
  int windows = 0;           // detection windows evaluated in it
  int positive_windows = 0;  // of which the SVM called positive
  // The strongest of those (at most kShownWindows), in frame pixels.
  static constexpr std::size_t kShownWindows = 8;
  struct Box {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
    friend bool operator==(const Box&, const Box&) = default;
  };
  std::array<Box, kShownWindows> shown_windows{};
  std::size_t shown_count = 0;
};

struct CycleResult {
  std::uint64_t scan_seq = 0;
  std::int64_t stamp_ns = 0;     // the scan's start (CLOCK_REALTIME, or as recorded on replay)
  std::int64_t received_ns = 0;  // when the scan's last byte arrived
  bool had_frame = false;
  bool vision_skipped = false;   // shed: laser only although a frame was there
  std::vector<ClusterResult> clusters;
  bool alarm = false;            // a human inside the alarm zone (confirmed over scans if so set)

  // The cycle's inputs and intermediate results, for observers that show them (docs/view.md).
  // They point into the pipeline's own storage: valid only during CycleSink::on_cycle.
  const Scan* scan = nullptr;
  const Frame* frame = nullptr;                       // null: the cycle ran without a frame
  std::span<const laser::LaserDetection> detections;  // clusters[i] is detections[i]
  std::span<const CameraRegion> regions;              // one per cluster when the camera stage ran, else empty
};

// The camera half of a cycle: for each laser cluster, whether the camera saw it and P_camera.
// Called on the pipeline thread; an implementation may use worker threads inside, and must keep
// their exceptions on them. An exception out of classify() makes that cycle laser-only; the
// pipeline counts it (PipelineStats::vision_errors) and goes on (docs/reliability.md).
class CameraStage {
 public:
  virtual ~CameraStage() = default;
  // `p_camera` has one entry per detection, all nullopt on entry.
  virtual void classify(const Frame& frame, std::span<const laser::LaserDetection> detections,
                        std::span<std::optional<double>> p_camera) = 0;
  // classify(), while `alongside` runs on the calling thread: the laser's scoring of the same
  // detections, which writes only their score and probability, fields the camera half does not
  // read (docs/design.md, "A cycle on two cores"). alongside() runs exactly once, also when the
  // stage fails; it must not throw. This default runs the two one after the other.
  virtual void classify_alongside(const Frame& frame, std::span<const laser::LaserDetection> detections,
                                  std::span<std::optional<double>> p_camera,
                                  const std::function<void()>& alongside) {
    alongside();
    classify(frame, detections, p_camera);
  }
  // The regions of the last classify(), one per detection; empty if the stage does not tell.
  [[nodiscard]] virtual std::span<const CameraRegion> regions() const { return {}; }
};

// Receives every cycle in scan order, on the pipeline thread. Must not block.
class CycleSink {
 public:
  virtual ~CycleSink() = default;
  virtual void on_cycle(const CycleResult& result) = 0;
};

}  // namespace ugvwatch::pipeline
