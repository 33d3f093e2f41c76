// The written fragments load with the real configuration loader and give back the values.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <fstream>

#include "support/temp_dir.hpp"
#include "ugvwatch/calibration/calibration_toml.hpp"
#include "ugvwatch/config/load.hpp"

using namespace ugvwatch;
using namespace ugvwatch::calibration;

TEST_CASE("toml_float always reads back as a float, exactly", "[calibration]") {
  CHECK(toml_float(1.0) == "1.0");
  CHECK(toml_float(-0.0) == "0.0");
  CHECK(toml_float(0.1) == "0.1");
  CHECK(toml_float(-2.5e-7) == "-2.5e-07");
  CHECK(toml_float(664.6123456789012) == "664.6123456789012");
  CHECK_THROWS(toml_float(std::numeric_limits<double>::quiet_NaN()));
  CHECK_THROWS(toml_float(std::numeric_limits<double>::infinity()));
}

TEST_CASE("an intrinsics fragment loads as the [calibration] it describes", "[calibration]") {
  const Intrinsics in{662.123456789, 657.5, 380.25, 236.75, -0.2401, 0.0712, 0.00071, -0.00042, 0.0105};
  const auto text = intrinsics_toml(in, "from a test\nsecond line");
  CHECK(text.starts_with("# from a test\n# second line\n[calibration]\n"));
  ugvwatch::testing::TempDir dir;
  const auto path = dir.path() / "camera.toml";
  std::ofstream(path) << text;
  const auto loaded = config::load_config(path);
  INFO(loaded.error_text());
  REQUIRE(loaded.ok());
  const auto& c = loaded.value().calibration;
  CHECK(Intrinsics::from_settings(c) == in);
  // Keys it does not write keep the defaults.
  const config::CalibrationSettings defaults;
  CHECK(c.rotation == defaults.rotation);
  CHECK(c.translation == defaults.translation);
  CHECK(c.mount_height == defaults.mount_height);
}

TEST_CASE("an extrinsics fragment loads as the rotation and translation it describes", "[calibration]") {
  Extrinsics e;
  e.rotation = Eigen::AngleAxisd(1.234, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  e.translation = Eigen::Vector3d(0.031, -0.118, 0.052);
  const auto text = extrinsics_toml(e, "extrinsics");
  const auto loaded = config::parse_config(text, "extrinsics.toml");
  INFO(text << loaded.error_text());
  REQUIRE(loaded.ok());
  const auto& c = loaded.value().calibration;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) CHECK(c.rotation[3 * r + k] == e.rotation(r, k));
    CHECK(c.translation[r] == e.translation(r));
  }
  const config::CalibrationSettings defaults;
  CHECK(c.fx == defaults.fx);
}
