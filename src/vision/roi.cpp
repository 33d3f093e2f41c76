#include "ugvwatch/vision/roi.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace ugvwatch::vision {

double roi_size_px(double object_m, double distance_m, double focal_px) {
  if (!(distance_m > 0.0) || !std::isfinite(distance_m))
    throw std::invalid_argument("roi_size_px: distance must be positive and finite");
  if (!(focal_px > 0.0) || !std::isfinite(focal_px))
    throw std::invalid_argument("roi_size_px: focal length must be positive and finite");
  return object_m * focal_px / distance_m;
}

double roi_height_px(double object_height_m, double frame_height_px, double focal_length_m, double distance_m,
                     double sensor_height_m) {
  if (!(sensor_height_m > 0.0)) throw std::invalid_argument("roi_height_px: sensor height must be positive");
  return roi_size_px(object_height_m, distance_m, frame_height_px * focal_length_m / sensor_height_m);
}

Roi place_roi(const CameraModel& camera, const ClusterProjection& projection, MetricSize size) {
  if (!projection.seen()) throw std::invalid_argument("place_roi: the cluster is not seen by the camera");
  Roi roi;
  roi.px_per_m_x = roi_size_px(1.0, projection.depth_m, camera.fx());
  roi.px_per_m_y = roi_size_px(1.0, projection.depth_m, camera.fy());
  const double width = size.width_m * roi.px_per_m_x;
  const double height = size.height_m * roi.px_per_m_y;
  const double centre_x = projection.centroid.x;
  const double centre_y = 0.5 * (projection.ground.y + projection.top.y);
  roi.rect = cv::Rect2d(centre_x - 0.5 * width, centre_y - 0.5 * height, width, height);
  return roi;
}

cv::Rect pixel_rect(const cv::Rect2d& rect) {
  const int x0 = static_cast<int>(std::lround(rect.x));
  const int y0 = static_cast<int>(std::lround(rect.y));
  const int w = std::max(1, static_cast<int>(std::lround(rect.width)));
  const int h = std::max(1, static_cast<int>(std::lround(rect.height)));
  return {x0, y0, w, h};
}

Visibility extract_region(const cv::Mat& frame, const cv::Rect& region, cv::Mat& out) {
  const cv::Rect inside = region & cv::Rect(0, 0, frame.cols, frame.rows);
  if (inside.width < min_visible_fraction * region.width ||
      inside.height < min_visible_fraction * region.height)
    return Visibility::cut_by_border;
  if (inside == region) {
    out = frame(region);  // a view: nothing to pad, so nothing to copy
    return Visibility::seen;
  }
  const int top = inside.y - region.y;
  const int left = inside.x - region.x;
  const int bottom = region.y + region.height - (inside.y + inside.height);
  const int right = region.x + region.width - (inside.x + inside.width);
  // `out` may still be a view into this frame (or an earlier one) from a region that needed no
  // padding: written into, it would overwrite the frame itself. Padded regions get storage of
  // their own, which later padded regions of the same size reuse.
  if (out.u == nullptr || out.isSubmatrix() || out.u == frame.u) out.release();
  cv::copyMakeBorder(frame(inside), out, top, bottom, left, right, cv::BORDER_REPLICATE);
  return Visibility::seen;
}

}  // namespace ugvwatch::vision
