// The frame size rule (docs/cameras.md, "Frame size and calibration"): which frame sizes a
// calibration can serve, and the intrinsics for a binned or enlarged frame.
#include <catch2/catch.hpp>

#include "ugvwatch/vision/frame_size.hpp"
#include "ugvwatch/vision/projection.hpp"

using namespace ugvwatch;
using namespace ugvwatch::vision;

TEST_CASE("vision: frames of the calibration's size, or an integer binning of it, are used and others refused",
          "[vision][frame_size]") {
  CHECK(judge_frame_size({752, 480}, {752, 480}).scale == FrameScale{1, 1});
  CHECK(judge_frame_size({4096, 4096}, {2048, 2048}).scale == FrameScale{1, 2});
  CHECK(judge_frame_size({752, 480}, {188, 120}).scale == FrameScale{1, 4});
  // Calibrated binned, streaming at full resolution.
  CHECK(judge_frame_size({376, 240}, {752, 480}).scale == FrameScale{2, 1});

  // What Aravis' fake camera gives for 4000x3000: clamped to its 2048x2048 sensor.
  const auto clamped = judge_frame_size({4000, 3000}, {2048, 2048});
  CHECK_FALSE(clamped.accepted());
  CHECK(clamped.reason ==
        "frame 2048x2048, calibration is for 4000x3000 (neither that size nor an integer binning of it)");
  // Another aspect, a crop, a non-integer ratio, binning on one axis only: refused.
  CHECK_FALSE(judge_frame_size({752, 480}, {640, 480}).accepted());
  CHECK_FALSE(judge_frame_size({752, 480}, {376, 480}).accepted());
  CHECK_FALSE(judge_frame_size({750, 480}, {500, 320}).accepted());
  CHECK_FALSE(judge_frame_size({752, 480}, {0, 0}).accepted());
}

TEST_CASE("vision: the scaled intrinsics put a point on the binned pixel that covers it", "[vision][frame_size]") {
  vision::CameraGeometry c;
  c.fx = 660.0;
  c.fy = 655.0;
  c.cx = 371.3;
  c.cy = 243.8;
  c.k1 = -0.21;
  c.k2 = 0.05;
  c.p1 = 0.001;
  c.p2 = -0.002;
  const CameraModel full(c, {752, 480});
  for (const int n : {2, 4}) {
    INFO("binning " << n);
    const CameraModel binned(scale_calibration(c, {1, n}), {752 / n, 480 / n});
    CHECK(binned.fx() == Approx(c.fx / n));
    CHECK(binned.fy() == Approx(c.fy / n));
    for (double x = 2.0; x <= 12.0; x += 2.5) {
      for (double y = -3.0; y <= 3.0; y += 1.5) {
        const Eigen::Vector3d point(x, y, -0.3);
        const auto p = full.project(point);
        const auto q = binned.project(point);
        REQUIRE(p);
        REQUIRE(q);
        // Binned pixel j covers full pixels n*j .. n*j+n-1, its centre at n*j + (n-1)/2.
        CHECK(p->x == Approx(n * q->x + (n - 1) / 2.0).margin(1e-9));
        CHECK(p->y == Approx(n * q->y + (n - 1) / 2.0).margin(1e-9));
      }
    }
  }
  // Enlarging undoes binning.
  const auto back = scale_calibration(scale_calibration(c, {1, 2}), {2, 1});
  CHECK(back.fx == Approx(c.fx));
  CHECK(back.cx == Approx(c.cx));
  CHECK(back.cy == Approx(c.cy));
  CHECK(back.k1 == c.k1);
  CHECK(back.rotation == c.rotation);
}
