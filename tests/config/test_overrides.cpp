#include "test_support.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/config/overrides.hpp"

using namespace ugvwatch::config;
using ugvwatch::config::testing::line_of;

namespace {

ugvwatch::Result<Config> with_overrides(const std::string& text, std::vector<std::string> overrides) {
  return parse_config(text, "ugvwatch.toml", overrides);
}

const std::string base =
    "[camera]\n"
    "backend = \"aravis\"\n"
    "[fusion]\n"
    "rule = \"max\"\n"
    "[alarm]\n"
    "destinations = [\"10.1.1.1:7000\", \"10.1.1.2:7000\"]\n"
    "zone = { x_min = 1.0, x_max = 8.0, y_min = -3.0, y_max = 3.0 }\n";

}  // namespace

TEST_CASE("config: the --set examples of docs/configuration.md", "[config]") {
  const auto result = with_overrides(
      base, {"camera.backend=\"none\"", "alarm.destinations=[\"127.0.0.1:5600\"]", "alarm.send_empty=true"});
  INFO(result.error_text());
  REQUIRE(result.ok());
  const auto& c = result.value();
  CHECK(c.camera.backend == CameraBackend::none);
  REQUIRE(c.alarm.destinations.size() == 1);
  CHECK(c.alarm.destinations[0].endpoint == HostPort{"127.0.0.1", 5600, HostKind::ipv4});
  CHECK(c.alarm.send_empty);
  CHECK(c.fusion.rule == FusionRule::max);  // untouched keys keep the file's value
}

TEST_CASE("config: overrides without a file apply to the defaults", "[config]") {
  const std::vector<std::string> overrides{"fusion.rule=\"bayes\"", "laser.address = \"tcp://[::1]:10940\""};
  const auto result = config_from_overrides(overrides);
  INFO(result.error_text());
  REQUIRE(result.ok());
  CHECK(result.value().fusion.rule == FusionRule::bayes);
  CHECK(result.value().laser.address.endpoint == HostPort{"::1", 10940, HostKind::ipv6});
  Config expected;
  expected.fusion.rule = FusionRule::bayes;
  expected.laser.address.endpoint = HostPort{"::1", 10940, HostKind::ipv6};
  CHECK(result.value() == expected);
}

TEST_CASE("config: an override adds a section the file does not have, and the last override wins",
          "[config]") {
  const auto result =
      with_overrides(base, {"tracking.enabled=true", "pipeline.workers=3", "pipeline.workers=4"});
  REQUIRE(result.ok());
  CHECK(result.value().tracking.enabled);
  CHECK(result.value().pipeline.workers == 4);
}

TEST_CASE("config: an override reaches into an inline table or replaces it", "[config]") {
  const auto one = with_overrides(base, {"alarm.zone.x_max=20.0"});
  INFO(one.error_text());
  REQUIRE(one.ok());
  CHECK(one.value().alarm.zone == AlarmZone{1.0, 20.0, -3.0, 3.0});
  // A whole inline table replaces the file's; keys it leaves out take their defaults.
  const auto whole = with_overrides(base, {"alarm.zone={ x_max = 4.0 }"});
  REQUIRE(whole.ok());
  CHECK(whole.value().alarm.zone == AlarmZone{0.0, 4.0, -5.0, 5.0});
}

TEST_CASE("config: an override with a bad value is an error naming the override", "[config]") {
  const auto result = with_overrides(base, {"fusion.rule=\"maxx\""});
  REQUIRE_FALSE(result.ok());
  REQUIRE(result.errors().size() == 1);
  CHECK(result.errors()[0].where == "--set");
  CHECK(result.error_text() == "--set fusion.rule: \"maxx\" is not one of \"max\", \"mean\", \"bayes\"");

  const auto range = with_overrides(base, {"fusion.threshold=2"});
  CHECK(range.error_text() == "--set fusion.threshold: 2 is not in the range [0, 1]");

  const auto type = with_overrides(base, {"pipeline.workers=\"two\""});
  CHECK(type.error_text() == "--set pipeline.workers: expected an integer, got a string (\"two\")");

  const auto destination = with_overrides(base, {"alarm.destinations=[\"127.0.0.1\"]"});
  CHECK(destination.error_text() ==
        "--set alarm.destinations[0]: \"127.0.0.1\" has no port (expected HOST:PORT)");
}

TEST_CASE("config: an override with an unknown key is an error", "[config]") {
  const auto key = with_overrides(base, {"fusion.rulez=\"max\""});
  CHECK(key.error_text() == "--set fusion.rulez: unknown key; did you mean fusion.rule?");
  const auto section = with_overrides(base, {"fusoin.rule=\"max\""});
  CHECK(section.error_text() == "--set fusoin: unknown section [fusoin]; did you mean [fusion]?");
  const auto zone = with_overrides(base, {"alarm.zone.z_max=1.0"});
  CHECK(zone.error_text() == "--set alarm.zone.z_max: unknown key; did you mean alarm.zone.x_max?");
}

TEST_CASE("config: an override that is not key=value TOML", "[config]") {
  CHECK(with_overrides(base, {"fusion.rule"}).error_text() ==
        "--set fusion.rule: expected section.key=value, e.g. --set 'fusion.rule=\"max\"'");
  CHECK(with_overrides(base, {"rule=\"max\""}).error_text() ==
        "--set rule: expected section.key=value with a dotted key such as fusion.rule");
  CHECK(with_overrides(base, {"fusion.rule="}).error_text() == "--set fusion.rule: no value after '='");
  CHECK_THAT(with_overrides(base, {"camera.backend=none"}).error_text(),
             Catch::StartsWith("--set camera.backend: none is not a TOML value (") &&
                 Catch::EndsWith("); a string needs quotes: --set 'camera.backend=\"none\"'"));
  CHECK(with_overrides(base, {"fusion.rule.deeper=1"}).error_text() ==
        "--set fusion.rule.deeper: fusion.rule is a string (\"max\"), not a table");
}

TEST_CASE("config: errors of the file come first, then those of the overrides, all collected", "[config]") {
  const std::string text = "[fusion]\nrule = \"maxx\"\n[pipeline]\nworkers = 0\n";
  const auto result = with_overrides(text, {"alarm.send_empty=1", "camera.fps=0"});
  REQUIRE(result.errors().size() == 4);
  CHECK(result.errors()[0].where == "ugvwatch.toml:" + std::to_string(line_of(text, "maxx")));
  CHECK(result.errors()[1].where == "ugvwatch.toml:" + std::to_string(line_of(text, "workers")));
  CHECK(result.errors()[2].to_string() ==
        "--set alarm.send_empty: expected true or false, got an integer (1)");
  CHECK(result.errors()[3].to_string() == "--set camera.fps: 0 is not in the range (0, 1000]");
}

TEST_CASE("config: an override replacing a bad file value fixes it", "[config]") {
  const auto result = with_overrides("[fusion]\nrule = \"maxx\"\n", {"fusion.rule=\"mean\""});
  INFO(result.error_text());
  CHECK(result.ok());
}

TEST_CASE("config: apply_override on a table keeps the other keys", "[config]") {
  auto table = toml::parse("[fusion]\nrule = \"max\"\nthreshold = 0.7\n");
  CHECK(apply_override(table, "fusion.rule=\"bayes\"").empty());
  CHECK(table["fusion"]["rule"].value<std::string>() == "bayes");
  CHECK(table["fusion"]["threshold"].value<double>() == 0.7);
  CHECK(table["fusion"]["rule"].node()->source().path != nullptr);
  CHECK(*table["fusion"]["rule"].node()->source().path == "--set");
}

TEST_CASE("config: load_config applies overrides to the shipped file", "[config]") {
  const std::vector<std::string> overrides{"camera.backend=\"none\"", "node.name=\"ugv2\""};
  const auto result = load_config(std::string(UGVWATCH_SOURCE_DIR) + "/config/ugvwatch.toml", overrides);
  INFO(result.error_text());
  REQUIRE(result.ok());
  Config expected;
  expected.camera.backend = CameraBackend::none;
  expected.node.name = "ugv2";
  CHECK(result.value() == expected);
}
