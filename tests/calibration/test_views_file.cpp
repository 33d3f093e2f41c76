// The calibrate-extrinsic input file: its three laser sources, the selection window, and errors
// that say where in the file the problem is.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "support/temp_dir.hpp"
#include "synthetic_views.hpp"
#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/calibration/views_file.hpp"

using namespace ugvwatch;
using namespace ugvwatch::calibration;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string scip_dump_line(const std::vector<std::uint32_t>& ranges) {
  std::string line = R"({"seq":0,"device_ms":1,"host_ns":2,"start":0,"end":)" +
                     std::to_string(ranges.size() - 1) + R"(,"ranges_mm":[)";
  for (std::size_t i = 0; i < ranges.size(); ++i) line += (i ? "," : "") + std::to_string(ranges[i]);
  return line + "]}\n";
}

}  // namespace

TEST_CASE("select_points keeps the valid readings inside the bearing and range window", "[calibration]") {
  Scan scan;
  scan.geometry = scip_dump_geometry(0);
  scan.ranges_mm.assign(1081, 5000);
  scan.ranges_mm[540] = 2000;  // straight ahead
  scan.ranges_mm[544] = 2100;  // +1 deg
  scan.ranges_mm[548] = 10;    // +2 deg: an error code
  scan.ranges_mm[552] = 2200;  // +3 deg
  scan.ranges_mm[556] = 2300;  // +4 deg: outside the bearing window
  std::vector<Eigen::Vector2d> points;
  select_points(scan, ScanWindow{-0.1, 3.0, 1.0, 3.0}, points);
  REQUIRE(points.size() == 3);
  CHECK(points[0].x() == Approx(2.0));
  CHECK(points[0].y() == Approx(0.0).margin(1e-12));
  const double b1 = std::numbers::pi / 180.0;
  CHECK(points[1].x() == Approx(2.1 * std::cos(b1)));
  CHECK(points[1].y() == Approx(2.1 * std::sin(b1)));  // positive: to the left
  CHECK(points[2].y() == Approx(2.2 * std::sin(3 * b1)));

  CHECK_THROWS_WITH(select_points(scan, ScanWindow{5.0, 3.0, 0.0, 1.0}, points),
                    Catch::Contains("bearing_deg"));
  CHECK_THROWS_WITH(select_points(scan, ScanWindow{0.0, 3.0, 2.0, 1.0}, points), Catch::Contains("range_m"));
}

TEST_CASE("a views file with points, a plane, and a scip-dump scan resolves to plane views",
          "[calibration]") {
  ugvwatch::testing::TempDir dir;
  std::vector<std::uint32_t> ranges(1081, 6000);
  for (std::size_t step = 530; step <= 550; ++step) ranges[step] = 2000;
  write(dir.path() / "scan.jsonl", scip_dump_line(ranges) + "\n" + scip_dump_line(ranges));
  write(dir.path() / "views.json", R"({
    "views": [
      {"name": "by hand", "plane": {"normal": [0, 0, 2], "distance": 4}, "laser_points": [[2.0, 0.1], [2.0, -0.1]]},
      {"plane": {"normal": [0.1, 0, -1], "distance": -2}, "scip_dump": "scan.jsonl",
       "select": {"bearing_deg": [-5, 5], "range_m": [1, 3]}}
    ]
  })");
  const auto file = read_views_file(dir.path() / "views.json");
  REQUIRE(file.views.size() == 2);
  CHECK(file.views[1].scip_dump == dir.path() / "scan.jsonl");  // relative to the views file
  const auto views = resolve_views(file, Intrinsics{});
  REQUIRE(views.size() == 2);
  CHECK(views[0].view.name == "by hand");
  CHECK(views[0].view.plane.normal.isApprox(Eigen::Vector3d(0, 0, 1)));
  CHECK(views[0].view.plane.distance == Approx(2.0));  // (n, d) scaled to a unit normal
  CHECK(views[0].view.laser_points.size() == 2);
  CHECK(views[1].view.name == "view 2");
  // Flipped so that d > 0 and normalised.
  CHECK(views[1].view.plane.normal.isApprox(Eigen::Vector3d(-0.1, 0, 1).normalized()));
  CHECK(views[1].view.plane.distance == Approx(2.0 / std::sqrt(1.01)));
  // Steps 530..550 (2.5 deg either side) of both scans.
  CHECK(views[1].view.laser_points.size() == 2 * 21);
  CHECK_FALSE(views[1].board.has_value());
}

TEST_CASE("a view's image gives its plane through the board pose", "[calibration]") {
  const auto scene = calibration::testing::extrinsic_scene();
  ugvwatch::testing::TempDir dir;
  const auto image = calibration::testing::render_board(scene.camera, scene.board, scene.poses[0]);
  REQUIRE(cv::imwrite((dir.path() / "board.png").string(), image));
  write(dir.path() / "views.json", R"({"board": {"inner_corners": "8x6", "square_m": 0.08},
    "views": [{"image": "board.png", "laser_points": [[2, 0], [2, 0.1], [2, 0.2]]}]})");
  const auto views = resolve_views(read_views_file(dir.path() / "views.json"), scene.camera.intrinsics);
  REQUIRE(views.size() == 1);
  CHECK(views[0].view.name == "view 1 (board.png)");
  REQUIRE(views[0].board.has_value());
  const auto truth = calibration::testing::true_plane(scene.poses[0]);
  const auto& plane = views[0].view.plane;
  CHECK(std::acos(std::min(1.0, plane.normal.dot(truth.normal))) * 180.0 / std::numbers::pi < 0.5);
  CHECK(std::abs(plane.distance - truth.distance) < 0.005);
  CHECK(views[0].board->reprojection_rms_px < 0.5);
}

TEST_CASE("views file errors name the file and the place", "[calibration]") {
  ugvwatch::testing::TempDir dir;
  const auto path = dir.path() / "views.json";
  const auto fails_with = [&](const std::string& text, const std::string& expected) {
    write(path, text);
    INFO(text);
    CHECK_THROWS_WITH(resolve_views(read_views_file(path), Intrinsics{}),
                      Catch::Contains(expected) && Catch::Contains("views.json"));
  };
  fails_with("{", "not valid JSON");
  fails_with(R"({"views": []})", "views: needs a non-empty array");
  fails_with(R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "laser_points": [], "colour": 1}]})",
             "views[0]: unknown key \"colour\"");
  fails_with(R"({"views": [{"laser_points": [[1, 2]]}]})", "views[0]: needs exactly one of \"image\"");
  fails_with(R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}}]})",
             "exactly one of \"laser_points\"");
  fails_with(R"({"views": [{"image": "a.png", "laser_points": [[1, 2]]}]})",
             "views[0].image: an image needs");
  fails_with(R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "scip_dump": "x.jsonl"}]})",
             "needs \"select\"");
  fails_with(R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "laser_points": [[1, "a"]]}]})",
             "views[0].laser_points[0][1]: expected a number");
  fails_with(R"({"views": [{"plane": {"normal": [0,0,0], "distance": 2}, "laser_points": [[1, 2]]}]})",
             "views[0].plane.normal: is zero");
  fails_with(R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "recording": "rec", "scans": [5, 2],
                 "select": {"bearing_deg": [-1, 1]}}]})",
             "views[0].scans: first is after last");
  fails_with(R"({"board": {"inner_corners": "8by6", "square_m": 0.08}, "views": []})", "board: ");

  write(dir.path() / "bad.jsonl", R"({"start":0,"end":3,"ranges_mm":[1,2]})");
  write(path, R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "scip_dump": "bad.jsonl",
                  "select": {"bearing_deg": [-1, 1]}}]})");
  CHECK_THROWS_WITH(resolve_views(read_views_file(path), Intrinsics{}),
                    Catch::Contains("bad.jsonl:1") && Catch::Contains("2 ranges for steps 0..3"));

  std::vector<std::uint32_t> ranges(1081, 6000);
  write(dir.path() / "wall.jsonl", scip_dump_line(ranges));
  write(path, R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "scip_dump": "wall.jsonl",
                  "select": {"bearing_deg": [-1, 1], "range_m": [1, 3]}}]})");
  CHECK_THROWS_WITH(
      resolve_views(read_views_file(path), Intrinsics{}),
      Catch::Contains("view 1") && Catch::Contains("no valid laser reading lies in the window"));

  write(path,
        R"({"views": [{"plane": {"normal": [0,0,1], "distance": 2}, "recording": "missing-rec", "scans": 0,
                  "select": {"bearing_deg": [-1, 1]}}]})");
  CHECK_THROWS_WITH(resolve_views(read_views_file(path), Intrinsics{}), Catch::Contains("missing-rec"));
}
