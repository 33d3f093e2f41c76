// Intrinsics recovered from checkerboard images rendered through a known camera, and the errors a
// user meets: no images, unreadable ones, a size mismatch, too few boards.
#include <catch2/catch.hpp>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/temp_dir.hpp"
#include "synthetic_views.hpp"
#include "ugvwatch/calibration/camera_calibration.hpp"
#include "ugvwatch/calibration/error.hpp"

using namespace ugvwatch::calibration;
namespace fs = std::filesystem;

namespace {

// A Firefly-MV-like camera with a visible barrel distortion.
const testing::CameraTruth truth{{662.0, 657.5, 380.4, 236.8, -0.24, 0.07, 0.0007, -0.0004, 0.0}, {752, 480}};
const Checkerboard board{{9, 6}, 0.03};

std::vector<fs::path> write_board_images(const fs::path& dir) {
  std::vector<fs::path> paths;
  const auto poses = testing::camera_calibration_poses(truth, board);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    testing::RenderOptions options;
    options.seed = 100 + i;
    const auto path = dir / ("board-" + std::to_string(10 + i) + ".png");
    REQUIRE(cv::imwrite(path.string(), testing::render_board(truth, board, poses[i], options)));
    paths.push_back(path);
  }
  return paths;
}

}  // namespace

TEST_CASE("calibrate_camera recovers the intrinsics of rendered board images", "[calibration]") {
  ugvwatch::testing::TempDir dir;
  auto images = write_board_images(dir.path());
  REQUIRE(images.size() >= 10);  // the pose set covers the image from two distances
  const auto blank = dir.path() / "no-board.png";
  REQUIRE(cv::imwrite(blank.string(), cv::Mat(480, 752, CV_8U, cv::Scalar(128))));
  images.insert(images.begin() + 3, blank);

  const auto result = calibrate_camera(images, board);
  const auto& k = result.intrinsics;
  INFO("fx " << k.fx << " fy " << k.fy << " cx " << k.cx << " cy " << k.cy << " k1 " << k.k1 << " k2 " << k.k2
             << " p1 " << k.p1 << " p2 " << k.p2 << " k3 " << k.k3 << " rms " << result.rms_px);
  // Stated tolerances (docs/calibration.md): focal lengths within 0.5 %, principal point within
  // 0.5 % of the image size, RMS below 0.5 px.
  CHECK(k.fx == Approx(truth.intrinsics.fx).epsilon(0.005));
  CHECK(k.fy == Approx(truth.intrinsics.fy).epsilon(0.005));
  CHECK(std::abs(k.cx - truth.intrinsics.cx) < 0.005 * truth.image_size.width);
  CHECK(std::abs(k.cy - truth.intrinsics.cy) < 0.005 * truth.image_size.height);
  CHECK(result.rms_px < 0.5);
  CHECK(result.image_size == truth.image_size);

  // The radial distortion as a whole (k1, k2, k3 trade off against each other): out to the largest
  // radius at which the images show a corner, the recovered radial displacement f r (1 + k1 r^2 +
  // k2 r^4 + k3 r^6) is within 0.5 px of the true one.
  double max_radius = 0.0;
  for (const auto& pose : testing::camera_calibration_poses(truth, board)) {
    std::vector<cv::Point2f> pixels, rays;
    cv::projectPoints(board.object_points(), pose.rvec, pose.tvec, truth.intrinsics.camera_matrix(),
                      truth.intrinsics.distortion(), pixels);
    cv::undistortPoints(pixels, rays, truth.intrinsics.camera_matrix(), truth.intrinsics.distortion());
    for (const auto& r : rays) max_radius = std::max(max_radius, std::hypot(double(r.x), double(r.y)));
  }
  REQUIRE(max_radius > 0.5);  // the corners reach well into the distorted part of the image
  const auto radial = [](const Intrinsics& in, double r) {
    const double r2 = r * r;
    return r * (1.0 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3)));
  };
  double worst_px = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double r = max_radius * i / 100.0;
    worst_px = std::max(worst_px, truth.intrinsics.fx * std::abs(radial(k, r) - radial(truth.intrinsics, r)));
  }
  INFO("largest radial displacement difference " << worst_px << " px out to r = " << max_radius);
  CHECK(worst_px < 0.5);

  REQUIRE(result.board_not_found.size() == 1);
  CHECK(result.board_not_found[0] == blank);
  REQUIRE(result.per_image.size() == images.size() - 1);
  for (const auto& e : result.per_image) {
    CHECK(e.image != blank);
    CHECK(e.rms_px < 0.5);
  }
  const auto& s = result.standard_deviations;
  for (double sigma : {s.fx, s.fy, s.cx, s.cy, s.k1, s.k2}) {
    CHECK(std::isfinite(sigma));
    CHECK(sigma > 0.0);
  }
  CHECK(s.fx < 0.005 * k.fx);  // the data determine the focal length far better than the tolerance
}

TEST_CASE("calibrate_camera with k3 fixed leaves it zero", "[calibration]") {
  ugvwatch::testing::TempDir dir;
  const auto images = write_board_images(dir.path());
  CameraCalibrationOptions options;
  options.fix_k3 = true;
  const auto result = calibrate_camera(images, board, options);
  CHECK(result.intrinsics.k3 == 0.0);
  CHECK(result.intrinsics.fx == Approx(truth.intrinsics.fx).epsilon(0.005));
}

TEST_CASE("calibrate_camera errors name the file", "[calibration]") {
  ugvwatch::testing::TempDir dir;
  const auto images = write_board_images(dir.path());

  CHECK_THROWS_WITH(calibrate_camera({}, board), Catch::Contains("no images"));

  const auto small = dir.path() / "small.png";
  REQUIRE(cv::imwrite(small.string(), cv::Mat(240, 376, CV_8U, cv::Scalar(128))));
  std::vector<fs::path> mixed(images.begin(), images.begin() + 2);
  mixed.push_back(small);
  CHECK_THROWS_WITH(calibrate_camera(mixed, board),
                    Catch::Contains("small.png") && Catch::Contains("376x240") && Catch::Contains("752x480"));

  const auto broken = dir.path() / "broken.png";
  { std::ofstream(broken) << "not a png"; }
  CHECK_THROWS_WITH(calibrate_camera(std::vector<fs::path>{broken}, board),
                    Catch::Contains("broken.png") && Catch::Contains("cannot be read"));

  // Two boards and two blank images: too few, and the blank ones are named.
  std::vector<fs::path> few(images.begin(), images.begin() + 2);
  for (const char* name : {"blank-a.png", "blank-b.png"}) {
    const auto path = dir.path() / name;
    REQUIRE(cv::imwrite(path.string(), cv::Mat(480, 752, CV_8U, cv::Scalar(200))));
    few.push_back(path);
  }
  CHECK_THROWS_WITH(calibrate_camera(few, board),
                    Catch::Contains("found in 2 of 4") && Catch::Contains("at least 3") &&
                        Catch::Contains("blank-a.png") && Catch::Contains("blank-b.png"));

  // A board of the wrong size is "not found" in every image.
  CHECK_THROWS_WITH(calibrate_camera(images, Checkerboard{{7, 5}, 0.03}),
                    Catch::Contains("7x5 board was found in 0"));
}
