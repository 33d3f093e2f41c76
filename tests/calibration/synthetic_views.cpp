#include "synthetic_views.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace ugvwatch::calibration::testing {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

Eigen::Matrix3d rodrigues(const cv::Vec3d& rvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = r(i, k);
  return m;
}

cv::Matx33d scaled_camera_matrix(const Intrinsics& in, int s) {
  // Pixel u of the image covers sub-pixels s*u .. s*u + s - 1, whose centre is s*u + (s - 1) / 2.
  const double shift = (s - 1) / 2.0;
  return {in.fx * s, 0.0, in.cx * s + shift, 0.0, in.fy * s, in.cy * s + shift, 0.0, 0.0, 1.0};
}

// A rectangle of the board frame, its edges sampled so that lens distortion bends them.
std::vector<cv::Point3f> rectangle_outline(double x0, double y0, double x1, double y1, int per_edge) {
  std::vector<cv::Point3f> out;
  const double xs[4] = {x0, x1, x1, x0};
  const double ys[4] = {y0, y0, y1, y1};
  for (int e = 0; e < 4; ++e) {
    const int next = (e + 1) % 4;
    for (int k = 0; k < per_edge; ++k) {
      const double t = static_cast<double>(k) / per_edge;
      out.emplace_back(static_cast<float>(xs[e] + t * (xs[next] - xs[e])),
                       static_cast<float>(ys[e] + t * (ys[next] - ys[e])), 0.0f);
    }
  }
  return out;
}

}  // namespace

BoardPose board_pose(const Checkerboard& board, const Eigen::Vector3d& centre, double tilt_x_deg,
                     double tilt_y_deg, double spin_deg) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt_x_deg * deg, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(tilt_y_deg * deg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(spin_deg * deg, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  const Eigen::Vector3d board_centre((board.inner_corners.width - 1) * board.square_m / 2.0,
                                     (board.inner_corners.height - 1) * board.square_m / 2.0, 0.0);
  const Eigen::Vector3d t = centre - r * board_centre;
  cv::Matx33d rm;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) rm(i, k) = r(i, k);
  BoardPose pose;
  cv::Rodrigues(rm, pose.rvec);
  pose.tvec = cv::Vec3d(t.x(), t.y(), t.z());
  return pose;
}

PanelExtent panel_extent(const Checkerboard& board) {
  const double s = board.square_m;
  return {-1.5 * s, (board.inner_corners.width + 0.5) * s, -1.5 * s, (board.inner_corners.height + 0.5) * s};
}

bool panel_inside_image(const CameraTruth& camera, const Checkerboard& board, const BoardPose& pose,
                        double margin_px) {
  const auto e = panel_extent(board);
  std::vector<cv::Point2f> pixels;
  cv::projectPoints(rectangle_outline(e.x_min, e.y_min, e.x_max, e.y_max, 16), pose.rvec, pose.tvec,
                    camera.intrinsics.camera_matrix(), camera.intrinsics.distortion(), pixels);
  for (const auto& p : pixels) {
    if (p.x < margin_px || p.y < margin_px || p.x > camera.image_size.width - 1 - margin_px ||
        p.y > camera.image_size.height - 1 - margin_px)
      return false;
  }
  return true;
}

std::vector<BoardPose> camera_calibration_poses(const CameraTruth& camera, const Checkerboard& board) {
  std::vector<BoardPose> poses;
  const double width_m = (board.inner_corners.width + 2) * board.square_m;
  const double height_m = (board.inner_corners.height + 2) * board.square_m;
  // Distances at which the untilted panel spans about 55% and 40% of the image width.
  const double near = width_m * camera.intrinsics.fx / (0.55 * camera.image_size.width);
  const double far = width_m * camera.intrinsics.fx / (0.40 * camera.image_size.width);
  int k = 0;
  for (const double z : {near, far})
    for (const double gx : {-1.0, 0.0, 1.0})
      for (const double gy : {-1.0, 1.0}) {
        const double free_x = z * camera.image_size.width / (2.0 * camera.intrinsics.fx) - width_m / 2.0;
        const double free_y = z * camera.image_size.height / (2.0 * camera.intrinsics.fy) - height_m / 2.0;
        const double tilt_x = (k % 2 == 0 ? 1.0 : -1.0) * 22.0;
        const double tilt_y = (k % 3 == 0 ? -1.0 : 1.0) * 25.0;
        const double spin = (k % 4 < 2 ? 1.0 : -1.0) * 8.0;
        ++k;
        // As far towards the image's edge as the panel stays inside it: the distortion is seen
        // where it is largest.
        for (double reach = 1.0; reach >= 0.0; reach -= 0.05) {
          const Eigen::Vector3d centre(reach * gx * free_x, reach * gy * free_y, z);
          const auto pose = board_pose(board, centre, tilt_x, tilt_y, spin);
          if (panel_inside_image(camera, board, pose, 4.0)) {
            poses.push_back(pose);
            break;
          }
        }
      }
  return poses;
}

cv::Mat render_board(const CameraTruth& camera, const Checkerboard& board, const BoardPose& pose,
                     const RenderOptions& options) {
  const int s = options.supersampling;
  constexpr int shift_bits = 4;  // fillPoly's fixed-point vertices: 1/16 sub-pixel
  const cv::Matx33d k = scaled_camera_matrix(camera.intrinsics, s);
  const cv::Mat dist = camera.intrinsics.distortion();
  cv::Mat big(camera.image_size.height * s, camera.image_size.width * s, CV_8U, cv::Scalar(120));
  const auto fill = [&](const std::vector<cv::Point3f>& outline, int grey) {
    std::vector<cv::Point2f> pixels;
    cv::projectPoints(outline, pose.rvec, pose.tvec, k, dist, pixels);
    std::vector<cv::Point> fixed;
    for (const auto& p : pixels)
      fixed.emplace_back(static_cast<int>(std::lround(p.x * (1 << shift_bits))),
                         static_cast<int>(std::lround(p.y * (1 << shift_bits))));
    const std::vector<std::vector<cv::Point>> polygons{fixed};
    cv::fillPoly(big, polygons, cv::Scalar(grey), cv::LINE_8, shift_bits);
  };
  const auto e = panel_extent(board);
  fill(rectangle_outline(e.x_min, e.y_min, e.x_max, e.y_max, 32), 235);
  const double q = board.square_m;
  for (int row = -1; row < board.inner_corners.height; ++row)
    for (int col = -1; col < board.inner_corners.width; ++col)
      if ((row + col) % 2 == 0)
        fill(rectangle_outline(col * q, row * q, (col + 1) * q, (row + 1) * q, 8), 20);
  cv::Mat image;
  cv::resize(big, image, camera.image_size, 0, 0, cv::INTER_AREA);
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, cv::Size(0, 0), options.blur_sigma_px);
  cv::Mat noisy;
  blurred.convertTo(noisy, CV_32F);
  cv::Mat noise(noisy.size(), CV_32F);
  cv::RNG rng(options.seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
  noisy += noise;
  cv::Mat out;
  noisy.convertTo(out, CV_8U);  // saturating
  return out;
}

Plane true_plane(const BoardPose& pose) {
  const Eigen::Matrix3d r = rodrigues(pose.rvec);
  Plane plane;
  plane.normal = r.col(2);
  plane.distance = plane.normal.dot(Eigen::Vector3d(pose.tvec[0], pose.tvec[1], pose.tvec[2]));
  if (plane.distance < 0.0) {
    plane.normal = -plane.normal;
    plane.distance = -plane.distance;
  }
  return plane;
}

double step_bearing_rad(std::size_t step) {
  return (static_cast<double>(step) - 540.0) * 2.0 * std::numbers::pi / 1440.0;
}

Eigen::Vector2d laser_point(const LaserHit& hit) {
  const double b = step_bearing_rad(hit.step);
  return {hit.range_m * std::cos(b), hit.range_m * std::sin(b)};
}

std::vector<LaserHit> laser_hits_on_panel(const Extrinsics& e, const Checkerboard& board,
                                          const BoardPose& pose, double range_sigma_m, std::mt19937_64& rng) {
  const Eigen::Matrix3d rb = rodrigues(pose.rvec);
  const Eigen::Vector3d tb(pose.tvec[0], pose.tvec[1], pose.tvec[2]);
  const Plane plane = true_plane(pose);
  const auto extent = panel_extent(board);
  std::normal_distribution<double> noise(0.0, range_sigma_m);
  std::vector<LaserHit> hits;
  for (std::size_t step = 0; step <= 1080; ++step) {
    const double b = step_bearing_rad(step);
    const Eigen::Vector3d direction = e.rotation * Eigen::Vector3d(std::cos(b), std::sin(b), 0.0);
    const double along = plane.normal.dot(direction);
    if (std::abs(along) < 1e-9) continue;
    const double range = (plane.distance - plane.normal.dot(e.translation)) / along;
    if (!(range > 0.05)) continue;
    const Eigen::Vector3d on_board = rb.transpose() * (e.translation + range * direction - tb);
    if (on_board.x() < extent.x_min || on_board.x() > extent.x_max || on_board.y() < extent.y_min ||
        on_board.y() > extent.y_max)
      continue;
    hits.push_back({step, range + noise(rng)});
  }
  return hits;
}

std::vector<std::uint32_t> scan_with_board(const std::vector<LaserHit>& hits, double wall_m) {
  std::vector<std::uint32_t> ranges(1081, static_cast<std::uint32_t>(std::lround(wall_m * 1000.0)));
  for (const auto& h : hits) ranges[h.step] = static_cast<std::uint32_t>(std::lround(h.range_m * 1000.0));
  return ranges;
}

Extrinsics mounting(double yaw_deg, double pitch_deg, double roll_deg,
                    const Eigen::Vector3d& camera_in_laser) {
  // The configuration's default: camera z along laser x, camera x along -laser y, camera y along -z.
  Eigen::Matrix3d nominal;
  nominal << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  // Turns of the camera about its own axes: yaw about y (down), pitch about x (right), roll about z.
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(yaw_deg * deg, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(pitch_deg * deg, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(roll_deg * deg, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  Extrinsics e;
  e.rotation = turn.transpose() * nominal;
  e.translation = -e.rotation * camera_in_laser;
  return e;
}

ExtrinsicScene extrinsic_scene(std::size_t min_hits) {
  ExtrinsicScene scene;
  scene.camera = CameraTruth{{664.6, 662.0, 371.5, 243.0, -0.12, 0.03, 0.0, 0.0, 0.0}, {752, 480}};
  scene.board = Checkerboard{{8, 6}, 0.08};
  // The camera 5 cm behind, 3 cm left of and 12 cm below the laser, turned a few degrees.
  scene.laser_to_camera = mounting(3.0, -4.0, 1.5, Eigen::Vector3d(-0.05, 0.03, -0.12));
  struct Placement {
    double range_m, bearing_deg, tilt_x_deg, tilt_y_deg, spin_deg;
  };
  // Near and far (a pitch of the mounting and a vertical offset differ in how they grow with
  // range), left and right, tilted about the horizontal and the vertical axis both ways.
  const Placement placements[] = {
      {1.3, -8, 30, 25, 5},  {1.3, 8, -30, -25, -5},   {1.5, 0, 35, -10, 0},   {1.5, 0, -35, 10, 0},
      {1.8, -12, 20, 35, 5}, {1.8, 12, -20, -35, -5},  {2.2, 0, 30, 0, 0},     {2.2, 0, -30, 15, 10},
      {2.6, -12, 0, 35, 0},  {2.6, 12, 15, -35, 0},    {3.0, -5, -25, 20, -8}, {3.0, 5, 25, -20, 8},
      {3.4, 10, 30, 15, 3},  {3.4, -10, -30, -15, -3}, {2.0, 15, 35, 20, 0},   {2.0, -15, -35, -20, 0}};
  std::mt19937_64 no_noise(1);
  for (const auto& p : placements) {
    const double b = p.bearing_deg * deg;
    // The board's centre 8 cm below the scan plane, between the laser and the camera below it.
    const Eigen::Vector3d centre_laser(p.range_m * std::cos(b), p.range_m * std::sin(b), -0.08);
    const Eigen::Vector3d centre =
        scene.laser_to_camera.rotation * centre_laser + scene.laser_to_camera.translation;
    const auto pose = board_pose(scene.board, centre, p.tilt_x_deg, p.tilt_y_deg, p.spin_deg);
    if (!panel_inside_image(scene.camera, scene.board, pose, 4.0)) continue;
    if (laser_hits_on_panel(scene.laser_to_camera, scene.board, pose, 0.0, no_noise).size() < min_hits)
      continue;
    scene.poses.push_back(pose);
  }
  return scene;
}

}  // namespace ugvwatch::calibration::testing
