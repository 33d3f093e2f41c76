// The vision module as the pipeline uses it: a mono frame and the clusters of a scan in, per
// cluster whether the camera saw it, its ROI and P_camera out.
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>
#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/vision/adaptive_roi.hpp"
#include "ugvwatch/vision/hog_classifier.hpp"
#include "ugvwatch/vision/projection.hpp"
#include "ugvwatch/vision/roi.hpp"
#include "ugvwatch/vision/roi_method.hpp"

namespace ugvwatch::vision {

struct VisionOptions {
  RoiMethod method = RoiMethod::adaptive;
  MetricSize fixed_window = fixed_window_size;
  AdaptiveParams adaptive;
  ProjectionLimits limits;
};

struct ClusterVision {
  Visibility visibility = Visibility::behind_camera;
  cv::Rect roi;                    // the region that was classified (may extend past the image)
  std::optional<double> p_camera;  // set when seen
  bool positive = false;           // the module's class (binomial rule or the fixed window's sign)
  RoiDecision decision;            // details: windows, positives, k_thr
  ClusterProjection projection;
  [[nodiscard]] bool seen() const { return visibility == Visibility::seen; }
};

class VisionDetector {
 public:
  // Throws std::invalid_argument for an invalid model or options.
  VisionDetector(CameraModel camera, SvmModel model, VisionOptions options);

  VisionDetector(const VisionDetector&) = delete;
  VisionDetector& operator=(const VisionDetector&) = delete;

  // One cluster. Const and free of shared mutable state: the clusters of a scan may be processed
  // in parallel, each thread with its own workspace. `frame` is 8-bit mono of the camera's size
  // (else std::invalid_argument).
  [[nodiscard]] ClusterVision classify(const cv::Mat& frame, const laser::Cluster& cluster,
                                       RoiWorkspace& workspace) const;

  // classify() in its two halves. locate(): the projection and the region, which need no frame;
  // `seen()` then means a region is to be classified. classify_region(): the region's pixels
  // classified (visibility may still become cut_by_border or too_far). The result of the second
  // depends on nothing but the frame's pixels and `out.roi`, so a caller may keep it for another
  // cluster of the same frame with the same region.
  [[nodiscard]] ClusterVision locate(const laser::Cluster& cluster) const;
  void classify_region(const cv::Mat& frame, ClusterVision& out, RoiWorkspace& workspace) const;

  // All clusters of a scan, in order, into `out` (its storage is reused).
  void classify_all(const cv::Mat& frame, std::span<const laser::Cluster> clusters,
                    std::vector<ClusterVision>& out, RoiWorkspace& workspace) const;

  // The same classifier and options for another camera model (frames of another size, see
  // ugvwatch/vision/frame_size.hpp); the classifier is shared, not copied.
  [[nodiscard]] std::unique_ptr<VisionDetector> with_camera(CameraModel camera) const;

  [[nodiscard]] const CameraModel& camera() const { return camera_; }
  [[nodiscard]] const HogClassifier& classifier() const { return *classifier_; }
  [[nodiscard]] const VisionOptions& options() const { return options_; }

 private:
  VisionDetector(CameraModel camera, std::shared_ptr<const HogClassifier> classifier, VisionOptions options);
  void check_frame(const cv::Mat& frame) const;

  CameraModel camera_;
  VisionOptions options_;
  // Heap-held so that the adaptive classifier's reference to it stays valid; shared by the
  // detectors made with with_camera().
  std::shared_ptr<const HogClassifier> classifier_;
  AdaptiveRoiClassifier adaptive_;
};

}  // namespace ugvwatch::vision
