#include "test_support.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/config/to_toml.hpp"

using namespace ugvwatch::config;

TEST_CASE("config: to_toml of the defaults reads back as the defaults", "[config]") {
  const auto text = to_toml(Config{});
  const auto result = parse_config(text, "printed.toml");
  INFO(text << "\n" << result.error_text());
  REQUIRE(result.ok());
  CHECK(result.value() == Config{});
}

TEST_CASE("config: to_toml round-trips every kind of value", "[config]") {
  Config c;
  c.node.name = "ugv-7";
  c.laser.address.endpoint = HostPort{"fe80::1%eth0", 10941, HostKind::ipv6};
  c.camera.exposure_us = 1250.5;
  c.camera.gain_db = 6.0;
  c.camera.id = "quote\" and \\backslash";
  c.calibration.fx = 1.0 / 3.0 * 2000.0;  // a value without a short decimal form
  c.calibration.k1 = -1e-7;
  c.calibration.rotation = {0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0};
  c.vision.window_px = {128, 64};
  c.alarm.destinations = {{{"ff02::1", 5600, HostKind::ipv6}, Delivery::multicast},
                          {{"base", 5601, HostKind::name}, Delivery::unicast}};
  c.alarm.zone = AlarmZone{-1.5, 12.25, -4.0, 4.0};
  c.pipeline.sync_tolerance_ms = 4.0;
  c.pipeline.shed_policy = ShedPolicy::laser_only;
  c.fusion.rule = FusionRule::bayes;
  const auto text = to_toml(c);
  const auto result = parse_config(text, "printed.toml");
  INFO(text << "\n" << result.error_text());
  REQUIRE(result.ok());
  CHECK(result.value() == c);
}

TEST_CASE("config: to_toml writes sections in file order, unset values as comments", "[config]") {
  const auto text = to_toml(Config{});
  CHECK(text.rfind("[node]\nname = \"ugv1\"\nlog_level = \"info\"\n\n[laser]\n", 0) == 0);
  CHECK(text.find("# sync_tolerance_ms not set: 8.333333333333334\n") != std::string::npos);
  CHECK(text.find("zone = { x_min = 0.0, x_max = 10.0, y_min = -5.0, y_max = 5.0 }\n") != std::string::npos);
  CHECK(text.find("exposure = \"auto\"\n") != std::string::npos);
}
