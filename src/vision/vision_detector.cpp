#include "ugvwatch/vision/vision_detector.hpp"

#include <stdexcept>
#include <string>

namespace ugvwatch::vision {

VisionDetector::VisionDetector(CameraModel camera, SvmModel model, VisionOptions options)
    : VisionDetector(std::move(camera), std::make_shared<const HogClassifier>(std::move(model)), options) {}

VisionDetector::VisionDetector(CameraModel camera, std::shared_ptr<const HogClassifier> classifier,
                               VisionOptions options)
    : camera_(std::move(camera)),
      options_(options),
      classifier_(std::move(classifier)),
      adaptive_(*classifier_, options.adaptive) {}

std::unique_ptr<VisionDetector> VisionDetector::with_camera(CameraModel camera) const {
  return std::unique_ptr<VisionDetector>(new VisionDetector(std::move(camera), classifier_, options_));
}

ClusterVision VisionDetector::locate(const laser::Cluster& cluster) const {
  ClusterVision out;
  out.projection = project_cluster(camera_, cluster, options_.limits);
  out.visibility = out.projection.visibility;
  if (!out.projection.seen()) return out;
  const bool adaptive = options_.method == RoiMethod::adaptive;
  const Roi roi =
      place_roi(camera_, out.projection, adaptive ? options_.adaptive.region : options_.fixed_window);
  out.roi = pixel_rect(roi.rect);
  return out;
}

ClusterVision VisionDetector::classify(const cv::Mat& frame, const laser::Cluster& cluster,
                                       RoiWorkspace& ws) const {
  check_frame(frame);  // a wrong frame is an error whether or not this cluster is seen
  ClusterVision out = locate(cluster);
  if (out.seen()) classify_region(frame, out, ws);
  return out;
}

void VisionDetector::check_frame(const cv::Mat& frame) const {
  if (frame.type() != CV_8UC1 || frame.size() != camera_.image_size())
    throw std::invalid_argument(
        "vision: the frame must be 8-bit mono of " + std::to_string(camera_.image_size().width) + " x " +
        std::to_string(camera_.image_size().height) + " pixels, got " + std::to_string(frame.cols) + " x " +
        std::to_string(frame.rows) + " of type " + std::to_string(frame.type()));
}

void VisionDetector::classify_region(const cv::Mat& frame, ClusterVision& out, RoiWorkspace& ws) const {
  check_frame(frame);
  if (!out.seen()) throw std::invalid_argument("vision: classify_region of a cluster the camera does not see");
  const bool adaptive = options_.method == RoiMethod::adaptive;
  out.visibility = extract_region(frame, out.roi, ws.region);
  if (!out.seen()) return;

  // The scale of the pixel rectangle actually cut, so that rounding does not bias the pyramid.
  const double px_per_m_x =
      out.roi.width / (adaptive ? options_.adaptive.region.width_m : options_.fixed_window.width_m);
  const double px_per_m_y =
      out.roi.height / (adaptive ? options_.adaptive.region.height_m : options_.fixed_window.height_m);
  out.decision = adaptive ? adaptive_.classify(ws.region, px_per_m_x, px_per_m_y, ws)
                          : classify_fixed_window(*classifier_, ws.region, ws);
  if (!out.decision.evaluated) {
    // The region is smaller than one HOG window: too far for this camera.
    out.visibility = Visibility::too_far;
    return;
  }
  out.p_camera = out.decision.probability;
  out.positive = out.decision.positive;
}

void VisionDetector::classify_all(const cv::Mat& frame, std::span<const laser::Cluster> clusters,
                                  std::vector<ClusterVision>& out, RoiWorkspace& ws) const {
  out.resize(clusters.size());
  for (std::size_t i = 0; i < clusters.size(); ++i) out[i] = classify(frame, clusters[i], ws);
}

}  // namespace ugvwatch::vision
