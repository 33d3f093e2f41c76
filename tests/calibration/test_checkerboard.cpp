// The board description, its corner detection on a rendered image, and the --images expansion.
#include <catch2/catch.hpp>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/temp_dir.hpp"
#include "synthetic_views.hpp"
#include "ugvwatch/calibration/checkerboard.hpp"
#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/calibration/image_list.hpp"

using namespace ugvwatch::calibration;
namespace fs = std::filesystem;

TEST_CASE("board sizes parse as COLSxROWS inner corners", "[calibration]") {
  CHECK(parse_inner_corners("9x6") == cv::Size(9, 6));
  CHECK(parse_inner_corners("3X100") == cv::Size(3, 100));
  for (const char* bad : {"", "9", "9x", "x6", "9x6x", "2x6", "9x101", "9.5x6", "-9x6", "nine x six"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_inner_corners(bad),
                      Catch::Contains(std::string("\"") + bad + "\"") && Catch::Contains("COLSxROWS"));
  }
}

TEST_CASE("board validation names the square size", "[calibration]") {
  CHECK_NOTHROW(validate(Checkerboard{{9, 6}, 0.025}));
  CHECK_THROWS_WITH(validate(Checkerboard{{9, 6}, 0.0}), Catch::Contains("square"));
  CHECK_THROWS_WITH(validate(Checkerboard{{9, 6}, -0.1}), Catch::Contains("square"));
  CHECK_THROWS_WITH(validate(Checkerboard{{2, 6}, 0.1}), Catch::Contains("2x6"));
}

TEST_CASE("object points run row by row at the square pitch", "[calibration]") {
  const Checkerboard board{{4, 3}, 0.05};
  const auto points = board.object_points();
  REQUIRE(points.size() == 12);
  CHECK(points[0] == cv::Point3f(0.0f, 0.0f, 0.0f));
  CHECK(points[1].x == Approx(0.05));
  CHECK(points[4].y == Approx(0.05));
  CHECK(points[4].x == Approx(0.0));
  CHECK(points[11].x == Approx(0.15));
  CHECK(points[11].y == Approx(0.10));
}

TEST_CASE("corners found on a rendered board match their true projection", "[calibration]") {
  testing::CameraTruth camera{{660.0, 660.0, 376.0, 240.0, -0.2, 0.05, 0.0, 0.0, 0.0}, {752, 480}};
  const Checkerboard board{{9, 6}, 0.03};
  const auto pose = testing::board_pose(board, {0.02, -0.01, 0.6}, 15.0, -20.0, 5.0);
  REQUIRE(testing::panel_inside_image(camera, board, pose, 4.0));
  const cv::Mat image = testing::render_board(camera, board, pose);
  const auto corners = find_board_corners(image, board);
  REQUIRE(corners.has_value());
  std::vector<cv::Point2f> truth;
  cv::projectPoints(board.object_points(), pose.rvec, pose.tvec, camera.intrinsics.camera_matrix(),
                    camera.intrinsics.distortion(), truth);
  REQUIRE(corners->size() == truth.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    worst = std::max(worst, double(cv::norm((*corners)[i] - truth[i])));
  CHECK(worst < 0.3);  // px: sub-pixel refinement on a 2-grey-level-noise image

  const cv::Mat blank(480, 752, CV_8U, cv::Scalar(128));
  CHECK_FALSE(find_board_corners(blank, board).has_value());
}

TEST_CASE("image arguments: files, directories and globs, each file once", "[calibration]") {
  ugvwatch::testing::TempDir dir;
  const cv::Mat pixel(2, 2, CV_8U, cv::Scalar(0));
  fs::create_directories(dir.path() / "set");
  for (const char* name : {"b.png", "a.png", "c.JPG"})
    cv::imwrite((dir.path() / "set" / name).string(), pixel);
  std::ofstream(dir.path() / "set" / "notes.txt") << "not an image";

  const std::vector<std::string> from_dir{(dir.path() / "set").string()};
  const auto images = expand_image_arguments(from_dir);
  REQUIRE(images.size() == 3);
  CHECK(images[0].filename() == "a.png");
  CHECK(images[1].filename() == "b.png");
  CHECK(images[2].filename() == "c.JPG");

  const std::vector<std::string> mixed{(dir.path() / "set" / "b.png").string(),
                                       (dir.path() / "set" / "*.png").string()};
  const auto globbed = expand_image_arguments(mixed);
  REQUIRE(globbed.size() == 2);
  CHECK(globbed[0].filename() == "b.png");
  CHECK(globbed[1].filename() == "a.png");

  const std::vector<std::string> missing{(dir.path() / "nothing.png").string()};
  CHECK_THROWS_WITH(expand_image_arguments(missing),
                    Catch::Contains("nothing.png") && Catch::Contains("no such file"));
  const std::vector<std::string> no_match{(dir.path() / "set" / "*.bmp").string()};
  CHECK_THROWS_WITH(expand_image_arguments(no_match),
                    Catch::Contains("*.bmp") && Catch::Contains("matches no image"));
  fs::create_directories(dir.path() / "empty");
  const std::vector<std::string> empty{(dir.path() / "empty").string()};
  CHECK_THROWS_WITH(expand_image_arguments(empty),
                    Catch::Contains("empty") && Catch::Contains("no image file"));
}
