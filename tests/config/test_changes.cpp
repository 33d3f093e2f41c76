#include "test_support.hpp"
#include "ugvwatch/config/changes.hpp"
#include "ugvwatch/config/load.hpp"

using namespace ugvwatch::config;

TEST_CASE("config: equal configurations have no changes", "[config]") {
  const auto changes = compare_configs(Config{}, Config{});
  CHECK(changes.empty());
  CHECK_FALSE(changes.affects(ReloadScope::live));
}

TEST_CASE("config: a new laser address needs the laser driver restarted", "[config]") {
  Config reloaded;
  reloaded.laser.address.endpoint = HostPort{"10.0.0.2", 10940, HostKind::ipv4};
  const auto changes = compare_configs(Config{}, reloaded);
  REQUIRE(changes.changes.size() == 1);
  CHECK(changes.changes[0] == SettingChange{"laser.address", "\"tcp://192.168.0.10:10940\"",
                                            "\"tcp://10.0.0.2:10940\"", ReloadScope::laser_driver});
  CHECK(changes.affects(ReloadScope::laser_driver));
  CHECK_FALSE(changes.affects(ReloadScope::camera_driver));
  CHECK_FALSE(changes.affects(ReloadScope::process));
}

TEST_CASE("config: each kind of change is attributed to what must restart", "[config]") {
  Config reloaded;
  reloaded.fusion.threshold = 0.6;                // live
  reloaded.camera.backend = CameraBackend::none;  // camera driver
  reloaded.vision.roi = {3.2, 1.6};               // detectors
  reloaded.alarm.destinations.push_back(
      {{"239.0.0.1", 5600, HostKind::ipv4}, Delivery::multicast});  // output
  reloaded.record.directory = "rec";                                // recorder
  reloaded.pipeline.workers = 4;                                    // process
  const auto changes = compare_configs(Config{}, reloaded);
  REQUIRE(changes.changes.size() == 6);
  // In the order of the file.
  CHECK(changes.changes[0].key == "camera.backend");
  CHECK(changes.changes[0].scope == ReloadScope::camera_driver);
  CHECK(changes.changes[0].new_value == "\"none\"");
  CHECK(changes.changes[1].key == "vision.roi");
  CHECK(changes.changes[1].scope == ReloadScope::detectors);
  CHECK(changes.changes[1].old_value == "[3.0, 1.5]");
  CHECK(changes.changes[1].new_value == "[3.2, 1.6]");
  CHECK(changes.changes[2].key == "fusion.threshold");
  CHECK(changes.changes[2].scope == ReloadScope::live);
  CHECK(changes.changes[3].key == "alarm.destinations");
  CHECK(changes.changes[3].scope == ReloadScope::output);
  CHECK(changes.changes[3].new_value == "[\"127.0.0.1:5600\", \"239.0.0.1:5600\"]");
  CHECK(changes.changes[4].key == "pipeline.workers");
  CHECK(changes.changes[4].scope == ReloadScope::process);
  CHECK(changes.changes[5].key == "record.directory");
  CHECK(changes.changes[5].scope == ReloadScope::recorder);
  CHECK_FALSE(changes.affects(ReloadScope::laser_driver));
}

TEST_CASE("config: a frame rate change also changes the derived sync tolerance", "[config]") {
  Config reloaded;
  reloaded.camera.fps = 30.0;
  const auto changes = compare_configs(Config{}, reloaded);
  REQUIRE(changes.changes.size() == 2);
  CHECK(changes.changes[0].key == "camera.fps");
  CHECK(changes.changes[1].key == "pipeline.sync_tolerance_ms");
  CHECK(changes.changes[1].old_value == "8.333333333333334");   // 1000 / 60 / 2
  CHECK(changes.changes[1].new_value == "16.666666666666668");  // 1000 / 30 / 2

  // Setting the tolerance to what it already was is no change.
  Config explicit_same;
  explicit_same.pipeline.sync_tolerance_ms = 0.5 * 1000.0 / 60.0;
  CHECK(compare_configs(Config{}, explicit_same).empty());
}

TEST_CASE("config: comparing two loaded files", "[config]") {
  const auto before = parse_config("[laser]\nstall_timeout_ms = 500\n[fusion]\nrule = \"mean\"\n", "a.toml");
  const auto after = parse_config("[laser]\nstall_timeout_ms = 800\n[fusion]\nrule = \"max\"\n", "b.toml");
  REQUIRE(before.ok());
  REQUIRE(after.ok());
  const auto changes = compare_configs(before.value(), after.value());
  REQUIRE(changes.changes.size() == 2);
  CHECK(changes.changes[0] ==
        SettingChange{"laser.stall_timeout_ms", "500", "800", ReloadScope::laser_driver});
  CHECK(changes.changes[1] == SettingChange{"fusion.rule", "\"mean\"", "\"max\"", ReloadScope::live});
}
