#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "ugvwatch/vision/roi.hpp"
#include "vision/paper_frame.hpp"

using namespace ugvwatch;
using namespace ugvwatch::vision;

namespace {

ClusterProjection seen_at(const CameraModel& camera, double x, double y) {
  const auto p = project_cluster(camera, laser::make_cluster({0}, {{x, y}}), ProjectionLimits{});
  REQUIRE(p.seen());
  return p;
}

}  // namespace

TEST_CASE("vision: Eq. 1 with hand-computed values", "[vision][roi]") {
  // 1.75 m at 10 m with fy = 664.6 px: 1.75 * 664.6 / 10 = 116.305 px.
  CHECK(roi_size_px(1.75, 10.0, 664.6) == Approx(116.305));
  // The paper's form: 4 mm lens, 480 rows of 6 um (2.88 mm sensor): f = 666.667 px;
  // 1.75 m at 10 m: 1.75 * 480 * 0.004 / (10 * 0.00288) = 116.6667 px.
  CHECK(roi_height_px(1.75, 480.0, 0.004, 10.0, 0.00288) == Approx(116.6667).epsilon(1e-6));
  // Section 7.3: the 2.4 m fixed window fills the 480 rows at 3.33 m and shrinks to the 128 px
  // window at 12.5 m (with this camera's fy of 666.7 px).
  CHECK(roi_height_px(2.4, 480.0, 0.004, 10.0 / 3.0, 0.00288) == Approx(480.0));
  CHECK(roi_height_px(2.4, 480.0, 0.004, 12.5, 0.00288) == Approx(128.0));
  CHECK_THROWS_AS(roi_size_px(1.75, 0.0, 664.6), std::invalid_argument);
  CHECK_THROWS_AS(roi_size_px(1.75, 10.0, -1.0), std::invalid_argument);
}

TEST_CASE("vision: fixed window of a person at 8 m ahead of a level camera", "[vision][roi]") {
  const CameraModel camera(vision::CameraGeometry{}, testing::kPaperFrameSize);
  const Roi roi = place_roi(camera, seen_at(camera, 8.0, 0.0), fixed_window_size);
  // By hand: ground row 240 + 664.6 * 0.60 / 8 = 289.845; head row 240 - 664.6 * 1.15 / 8 = 144.46375;
  // centre row 217.154375; window 2.4 m = 199.38 px high, 1.2 m = 99.69 px wide, centred on column 376.
  CHECK(roi.rect.x == Approx(326.155));
  CHECK(roi.rect.y == Approx(117.464375));
  CHECK(roi.rect.width == Approx(99.69));
  CHECK(roi.rect.height == Approx(199.38));
  CHECK(roi.px_per_m_y == Approx(83.075));
  const cv::Rect pixels = pixel_rect(roi.rect);
  CHECK(pixels == cv::Rect(326, 117, 100, 199));
}

TEST_CASE("vision: adaptive region of a person at 8 m, 1 m to the left", "[vision][roi]") {
  const CameraModel camera(vision::CameraGeometry{}, testing::kPaperFrameSize);
  const Roi roi = place_roi(camera, seen_at(camera, 8.0, 1.0), adaptive_region_size);
  // Column 376 - 664.6 * 1 / 8 = 292.925; region 3.0 m = 249.225 px high, 1.5 m = 124.6125 px wide.
  CHECK(roi.rect.x + roi.rect.width / 2 == Approx(292.925));
  CHECK(roi.rect.y + roi.rect.height / 2 == Approx(217.154375));
  CHECK(roi.rect.height == Approx(249.225));
  CHECK(roi.rect.width == Approx(124.6125));
}

TEST_CASE("vision: regions cut by the border are padded or, when mostly outside, not seen", "[vision][roi]") {
  cv::Mat frame(480, 752, CV_8UC1);
  for (int r = 0; r < frame.rows; ++r)
    for (int c = 0; c < frame.cols; ++c)
      frame.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((r + 3 * c) % 251);
  cv::Mat out;
  // Inside: a plain copy.
  REQUIRE(extract_region(frame, cv::Rect(10, 20, 64, 128), out) == Visibility::seen);
  CHECK(cv::countNonZero(out != frame(cv::Rect(10, 20, 64, 128))) == 0);
  // 30 of 100 rows above the image: padded by replicating row 0, the rest copied.
  REQUIRE(extract_region(frame, cv::Rect(100, -30, 50, 100), out) == Visibility::seen);
  REQUIRE(out.size() == cv::Size(50, 100));
  for (int r = 0; r < 30; ++r) CHECK(cv::countNonZero(out.row(r) != frame(cv::Rect(100, 0, 50, 1))) == 0);
  CHECK(cv::countNonZero(out.rowRange(30, 100) != frame(cv::Rect(100, 0, 50, 70))) == 0);
  // 60 % of the width outside on the right: not seen.
  CHECK(extract_region(frame, cv::Rect(752 - 40, 100, 100, 100), out) == Visibility::cut_by_border);
  // Exactly half inside still counts as seen.
  CHECK(extract_region(frame, cv::Rect(752 - 50, 100, 100, 100), out) == Visibility::seen);
}

TEST_CASE("vision: a padded region never writes into the frame a previous region was a view of", "[vision][roi]") {
  // The frame as the pipeline hands it over: a header over the driver's pixel buffer.
  std::vector<std::uint8_t> pixels(480u * 752u);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>((i * 7) % 253);
  const cv::Mat frame(480, 752, CV_8UC1, pixels.data());
  const auto original = pixels;
  cv::Mat out;
  // First a region inside the image (a view), then one of the same size cut by the top border:
  // the padding must go to storage of its own, not through the view into the frame.
  REQUIRE(extract_region(frame, cv::Rect(200, 100, 96, 192), out) == Visibility::seen);
  REQUIRE(extract_region(frame, cv::Rect(300, -40, 96, 192), out) == Visibility::seen);
  CHECK(pixels == original);
  CHECK(cv::countNonZero(out.rowRange(40, 192) != frame(cv::Rect(300, 0, 96, 152))) == 0);
  // Also when the view came from an OpenCV-allocated frame.
  cv::Mat owned = frame.clone();
  const cv::Mat before = owned.clone();
  REQUIRE(extract_region(owned, cv::Rect(0, 0, 752, 480), out) == Visibility::seen);  // the whole frame
  REQUIRE(extract_region(owned, cv::Rect(-10, 0, 752, 480), out) == Visibility::seen);
  CHECK(cv::countNonZero(owned != before) == 0);
}
