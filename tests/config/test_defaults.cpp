#include <cmath>
#include <fstream>
#include <sstream>

#include "test_support.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/config/to_toml.hpp"

using namespace ugvwatch::config;

namespace {
const std::string shipped_config = std::string(UGVWATCH_SOURCE_DIR) + "/config/ugvwatch.toml";
}

TEST_CASE("config: defaults are the paper's values", "[config]") {
  const Config c;
  CHECK(c.segmentation.jump_distance == 0.30);   // T_delta, Sec. 7.3
  CHECK(c.segmentation.merge_distance == 0.30);  // "the value of T_delta is the same as before"
  CHECK(c.segmentation.min_points == 3);         // "less than three points are discarded"
  CHECK(c.laser_model.rounds == 20);             // T = 20
  CHECK(c.vision.roi == std::array<double, 2>{3.0, 1.5});
  CHECK(c.vision.min_window == std::array<double, 2>{2.0, 1.0});
  CHECK(c.vision.fixed_roi == std::array<double, 2>{2.4, 1.2});
  CHECK(c.vision.window_px == std::array<int, 2>{128, 64});
  CHECK(c.vision.stride_px == 8);
  CHECK(c.vision.svm_platt_a == -3.82);
  CHECK(c.vision.svm_platt_b == 0.56);
  CHECK(c.vision.max_range == 15.63);
  CHECK(c.vision.method == RoiMethod::adaptive);
  CHECK(c.fusion.threshold == 0.5);
  CHECK(c.fusion.rule == FusionRule::mean);
  CHECK(c.camera.width == 752);
  CHECK(c.camera.height == 480);
  CHECK(c.camera.fps == 60.0);
}

TEST_CASE("config: default intrinsics give the Firefly MV's 59 degree field of view", "[config]") {
  const Config c;
  const double pi = std::acos(-1.0);
  const double horizontal_fov_deg = 2.0 * std::atan(c.camera.width / 2.0 / c.calibration.fx) * 180.0 / pi;
  CHECK(horizontal_fov_deg == Approx(59.0).margin(0.01));
  CHECK(c.calibration.cx == c.camera.width / 2.0);
  CHECK(c.calibration.cy == c.camera.height / 2.0);
}

TEST_CASE("config: contract defaults of docs/configuration.md", "[config]") {
  const Config c;
  CHECK(c.node.name == "ugv1");
  CHECK(c.laser.address.to_string() == "tcp://192.168.0.10:10940");
  CHECK(c.laser.address.endpoint.host == "192.168.0.10");
  CHECK(c.laser.address.endpoint.port == 10940);
  CHECK(c.camera.backend == CameraBackend::dc1394);
  CHECK(c.camera.id.empty());
  REQUIRE(c.alarm.destinations.size() == 1);
  CHECK(c.alarm.destinations[0].to_string() == "127.0.0.1:5600");
  CHECK_FALSE(c.alarm.send_empty);
}

TEST_CASE("config: default calibration maps a point ahead of the laser onto the optical axis, below it",
          "[config]") {
  const Config c;
  const auto& r = c.calibration.rotation;
  const auto& t = c.calibration.translation;
  const std::array<double, 3> ahead{5.0, 0.0, 0.0};  // REP-103: 5 m straight ahead
  std::array<double, 3> camera{};
  for (int i = 0; i < 3; ++i)
    camera[i] = r[3 * i] * ahead[0] + r[3 * i + 1] * ahead[1] + r[3 * i + 2] * ahead[2] + t[i];
  CHECK(camera[0] == 0.0);    // centred
  CHECK(camera[1] == -0.10);  // 0.10 m above the camera (y down)
  CHECK(camera[2] == 5.0);    // 5 m in front
  const std::array<double, 3> left{0.0, 1.0, 0.0};
  CHECK(r[0] * left[0] + r[1] * left[1] + r[2] * left[2] == -1.0);  // left of the laser is -x in the image
}

TEST_CASE("config: sync tolerance defaults to half a frame period", "[config]") {
  Config c;
  CHECK(sync_tolerance_ms(c) == Approx(1000.0 / 60.0 / 2.0));
  c.camera.fps = 25.0;
  CHECK(sync_tolerance_ms(c) == Approx(20.0));
  c.pipeline.sync_tolerance_ms = 3.0;
  CHECK(sync_tolerance_ms(c) == 3.0);
}

TEST_CASE("config: an empty file gives the defaults", "[config]") {
  const auto result = parse_config("", "empty.toml");
  REQUIRE(result.ok());
  CHECK(result.value() == Config{});
}

TEST_CASE("config: the shipped config/ugvwatch.toml loads and equals the built-in defaults", "[config]") {
  const auto result = load_config(shipped_config);
  INFO(result.error_text());
  REQUIRE(result.ok());
  CHECK(result.value() == Config{});
}

TEST_CASE("config: the shipped config sets every key (it documents all of them)", "[config]") {
  std::ifstream file(shipped_config);
  std::stringstream text;
  text << file.rdbuf();
  const auto shipped = text.str();
  // to_toml writes every key once as "name = value" (and an unset one as "# name not set"); each
  // must appear in the shipped file as an assignment (commented out only for the unset one).
  std::istringstream lines(to_toml(Config{}));
  std::string line;
  std::string section;
  int checked = 0;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    if (line.front() == '[') {
      section = line;
      CHECK(shipped.find("\n" + line + "\n") != std::string::npos);
      continue;
    }
    const bool unset = line.rfind("# ", 0) == 0;
    const auto name = unset ? line.substr(2, line.find(' ', 2) - 2) : line.substr(0, line.find(' '));
    INFO(section << " " << name);
    CHECK(shipped.find("\n" + std::string(unset ? "# " : "") + name + " = ") != std::string::npos);
    ++checked;
  }
  CHECK(checked == 109);  // 15 sections; a new key must be documented in the shipped file too
}

TEST_CASE("config: a missing file is an error naming it", "[config]") {
  const auto result = load_config("no-such-dir/ugvwatch.toml");
  REQUIRE_FALSE(result.ok());
  REQUIRE(result.errors().size() == 1);
  CHECK(result.errors()[0].where == "no-such-dir/ugvwatch.toml");
  CHECK(result.errors()[0].message == "cannot read: No such file or directory");
}

TEST_CASE("config: a directory instead of a file is an error", "[config]") {
  const auto result = load_config(UGVWATCH_SOURCE_DIR);
  REQUIRE_FALSE(result.ok());
  CHECK(result.errors()[0].message == "cannot read: is a directory");
}

TEST_CASE("config: docs/configuration.md has a row for every key, in its section", "[config]") {
  std::ifstream file(std::string(UGVWATCH_SOURCE_DIR) + "/docs/configuration.md");
  std::stringstream text;
  text << file.rdbuf();
  const auto docs = text.str();
  REQUIRE_FALSE(docs.empty());
  std::istringstream lines(to_toml(Config{}));
  std::string line;
  std::string section_text;
  int checked = 0;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    if (line.front() == '[') {
      const auto heading = docs.find("\n### " + line + "\n");
      INFO(line);
      REQUIRE(heading != std::string::npos);
      const auto next = docs.find("\n### ", heading + 1);
      section_text = docs.substr(heading, next == std::string::npos ? std::string::npos : next - heading);
      continue;
    }
    const bool unset = line.rfind("# ", 0) == 0;
    const auto name = unset ? line.substr(2, line.find(' ', 2) - 2) : line.substr(0, line.find(' '));
    INFO(name);
    // A row starts with the key, possibly sharing it with siblings: "| `fx`, `fy` |".
    const bool has_row = section_text.find("\n| `" + name + "` |") != std::string::npos ||
                         section_text.find("\n| `" + name + "`, ") != std::string::npos ||
                         section_text.find(", `" + name + "` |") != std::string::npos ||
                         section_text.find(", `" + name + "`, ") != std::string::npos;
    CHECK(has_row);
    ++checked;
  }
  CHECK(checked == 109);
}
