// The two subcommands end to end on files the test writes: calibrate-camera on rendered board
// images, then calibrate-extrinsic with those intrinsics on rendered views and laser scans; both
// outputs load with the configuration loader and hold the true values within the stated
// tolerances.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "support/child_process.hpp"
#include "support/temp_dir.hpp"
#include "synthetic_views.hpp"
#include "ugvwatch/calibration/calibration_toml.hpp"
#include "ugvwatch/config/load.hpp"

using namespace ugvwatch;
using namespace ugvwatch::calibration;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct Run {
  int code;
  std::string out, err;
};

Run run_cli(std::vector<std::string> args) {
  args.insert(args.begin(), UGVWATCH_CLI_PATH);
  ugvwatch::testing::ChildProcess child(args);
  REQUIRE(child.started());
  const int code = child.finish(120s);
  return {code, child.out(), child.err()};
}

void write_camera_images(const calibration::testing::CameraTruth& camera, const Checkerboard& board,
                         const fs::path& dir) {
  fs::create_directories(dir);
  const auto poses = calibration::testing::camera_calibration_poses(camera, board);
  REQUIRE(poses.size() >= 10);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    calibration::testing::RenderOptions options;
    options.seed = 7 + i;
    REQUIRE(cv::imwrite((dir / ("cam-" + std::to_string(10 + i) + ".png")).string(),
                        calibration::testing::render_board(camera, board, poses[i], options)));
  }
}

std::string scip_dump_line(const std::vector<std::uint32_t>& ranges) {
  std::string line = R"({"seq":0,"device_ms":0,"host_ns":0,"start":0,"end":1080,"ranges_mm":[)";
  for (std::size_t i = 0; i < ranges.size(); ++i) line += (i ? "," : "") + std::to_string(ranges[i]);
  return line + "]}\n";
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

// Writes the images, the laser data and views.json of the extrinsic scene; odd views give their
// laser points, even ones a scip-dump scan with a selection window.
void write_extrinsic_views(const calibration::testing::ExtrinsicScene& scene, const fs::path& dir,
                           std::size_t count) {
  std::mt19937_64 rng(42);
  std::string views;
  for (std::size_t i = 0; i < count; ++i) {
    const auto& pose = scene.poses[i];
    const std::string image = "view-" + std::to_string(i) + ".png";
    calibration::testing::RenderOptions options;
    options.seed = 300 + i;
    REQUIRE(cv::imwrite((dir / image).string(),
                        calibration::testing::render_board(scene.camera, scene.board, pose, options)));
    const auto hits =
        calibration::testing::laser_hits_on_panel(scene.laser_to_camera, scene.board, pose, 0.010, rng);
    std::string view = R"({"image": ")" + image + R"(", )";
    if (i % 2 == 1) {
      view += R"("laser_points": [)";
      for (std::size_t k = 0; k < hits.size(); ++k) {
        const auto p = calibration::testing::laser_point(hits[k]);
        view += (k ? ", [" : "[") + std::to_string(p.x()) + ", " + std::to_string(p.y()) + "]";
      }
      view += "]}";
    } else {
      const std::string scan = "scan-" + std::to_string(i) + ".jsonl";
      std::ofstream(dir / scan) << scip_dump_line(calibration::testing::scan_with_board(hits, 6.0));
      const double first =
          calibration::testing::step_bearing_rad(hits.front().step) * 180.0 / std::numbers::pi;
      const double last = calibration::testing::step_bearing_rad(hits.back().step) * 180.0 / std::numbers::pi;
      view += R"("scip_dump": ")" + scan + R"(", "select": {"bearing_deg": [)" + std::to_string(first - 0.5) +
              ", " + std::to_string(last + 0.5) + R"(], "range_m": [0.3, 5.0]}})";
    }
    views += (i ? ",\n  " : "  ") + view;
  }
  std::ofstream(dir / "views.json") << R"({"board": {"inner_corners": "8x6", "square_m": 0.08}, "views": [)"
                                    << "\n"
                                    << views << "\n]}\n";
}

}  // namespace

TEST_CASE("calibrate-camera then calibrate-extrinsic recover a known camera and mounting",
          "[calibration][cli]") {
  ugvwatch::testing::TempDir dir;
  const auto scene = calibration::testing::extrinsic_scene();
  REQUIRE(scene.poses.size() >= 8);

  // Intrinsics from a 9x6 board of 3 cm squares, through a glob; one image without a board.
  write_camera_images(scene.camera, Checkerboard{{9, 6}, 0.03}, dir.path() / "camera");
  REQUIRE(cv::imwrite((dir.path() / "camera" / "cam-99-empty.png").string(),
                      cv::Mat(480, 752, CV_8U, cv::Scalar(90))));
  const auto camera_toml = dir.path() / "camera.toml";
  const auto camera_run =
      run_cli({"calibrate-camera", "--images", (dir.path() / "camera" / "cam-*.png").string(), "--board",
               "9x6", "--square", "0.03", "--out", camera_toml.string()});
  INFO(camera_run.out << camera_run.err);
  REQUIRE(camera_run.code == 0);
  CHECK_THAT(camera_run.out, Catch::Contains("RMS reprojection error") && Catch::Contains("not found: ") &&
                                 Catch::Contains("cam-99-empty.png") && Catch::Contains("std dev"));
  const auto camera_config = config::load_config(camera_toml);
  INFO(camera_config.error_text());
  REQUIRE(camera_config.ok());
  const auto& c = camera_config.value().calibration;
  CHECK(c.fx == Approx(scene.camera.intrinsics.fx).epsilon(0.005));
  CHECK(c.fy == Approx(scene.camera.intrinsics.fy).epsilon(0.005));
  CHECK(std::abs(c.cx - scene.camera.intrinsics.cx) < 0.005 * 752);
  CHECK(std::abs(c.cy - scene.camera.intrinsics.cy) < 0.005 * 480);

  // Extrinsics with those intrinsics (the configuration written above), images and scans.
  write_extrinsic_views(scene, dir.path(), scene.poses.size());
  const auto extrinsic_toml = dir.path() / "extrinsic.toml";
  const auto extrinsic_run = run_cli({"calibrate-extrinsic", "--views", (dir.path() / "views.json").string(),
                                      "--config", camera_toml.string(), "--out", extrinsic_toml.string(),
                                      "--overlay", (dir.path() / "overlay").string()});
  INFO(extrinsic_run.out << extrinsic_run.err);
  REQUIRE(extrinsic_run.code == 0);
  CHECK_THAT(extrinsic_run.out, Catch::Contains("RMS point-to-plane distance") &&
                                    Catch::Contains("view-0.png") &&
                                    Catch::Contains("camera centre in the laser frame"));
  CHECK(fs::exists(dir.path() / "overlay" / "view-0-laser.png"));

  const auto loaded = config::load_config(extrinsic_toml);
  INFO(loaded.error_text());
  REQUIRE(loaded.ok());
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) rotation(r, k) = loaded.value().calibration.rotation[3 * r + k];
    translation(r) = loaded.value().calibration.translation[r];
  }
  const double rotation_error = angle_deg(rotation, scene.laser_to_camera.rotation);
  const double translation_error_mm = 1000.0 * (translation - scene.laser_to_camera.translation).norm();
  INFO("rotation error " << rotation_error << " deg, translation error " << translation_error_mm << " mm");
  CHECK(rotation_error < 0.5);
  CHECK(translation_error_mm < 20.0);
}

TEST_CASE("calibrate-camera: bad arguments exit 2, bad input exits 1, naming the problem",
          "[calibration][cli]") {
  ugvwatch::testing::TempDir dir;
  const auto out = (dir.path() / "out.toml").string();
  auto bad_board = run_cli({"calibrate-camera", "--images", dir.path().string(), "--board", "9by6",
                            "--square", "0.03", "--out", out});
  CHECK(bad_board.code == 2);
  CHECK_THAT(bad_board.err, Catch::Contains("--board") && Catch::Contains("9by6"));
  auto no_square =
      run_cli({"calibrate-camera", "--images", dir.path().string(), "--board", "9x6", "--out", out});
  CHECK(no_square.code == 2);
  CHECK_THAT(no_square.err, Catch::Contains("--square"));
  auto empty = run_cli({"calibrate-camera", "--images", dir.path().string(), "--board", "9x6", "--square",
                        "0.03", "--out", out});
  CHECK(empty.code == 1);
  CHECK_THAT(empty.err, Catch::Contains(dir.path().string()) && Catch::Contains("no image file"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("calibrate-extrinsic refuses parallel boards with a clear error", "[calibration][cli]") {
  ugvwatch::testing::TempDir dir;
  // Three boards facing the camera squarely, at 2, 2.5 and 3 m: all normals parallel.
  std::ofstream(dir.path() / "views.json") << R"({"views": [
    {"plane": {"normal": [0, 0, 1], "distance": 2.0}, "laser_points": [[2.0, -0.2], [2.0, 0.0], [2.0, 0.2]]},
    {"plane": {"normal": [0, 0, 1], "distance": 2.5}, "laser_points": [[2.5, -0.2], [2.5, 0.0], [2.5, 0.2]]},
    {"plane": {"normal": [0, 0, 1], "distance": 3.0}, "laser_points": [[3.0, -0.2], [3.0, 0.0], [3.0, 0.2]]}]})";
  const auto out = dir.path() / "extrinsic.toml";
  const auto run = run_cli(
      {"calibrate-extrinsic", "--views", (dir.path() / "views.json").string(), "--out", out.string()});
  CHECK(run.code == 1);
  CHECK_THAT(run.err, Catch::Contains("parallel or coplanar"));
  CHECK_FALSE(fs::exists(out));

  const auto bad_config = run_cli({"calibrate-extrinsic", "--views", (dir.path() / "views.json").string(),
                                   "--set", "calibration.fx=-1", "--out", out.string()});
  CHECK(bad_config.code == 2);
  CHECK_THAT(bad_config.err, Catch::Contains("calibration.fx"));
}
