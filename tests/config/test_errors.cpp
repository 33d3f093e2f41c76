#include "test_support.hpp"
#include "ugvwatch/config/load.hpp"

using namespace ugvwatch::config;
using ugvwatch::config::testing::line_of;
using ugvwatch::config::testing::only_error;
using ugvwatch::config::testing::where;

namespace {

void check_error(const std::string& text, std::string_view line_marker, std::string_view key,
                 std::string_view message) {
  const auto error = only_error(text);
  CHECK(error.where == where("ugvwatch.toml", line_of(text, line_marker)));
  CHECK(error.key == key);
  CHECK(error.message == message);
}

}  // namespace

TEST_CASE("config: error text is file:line: key: message", "[config]") {
  const std::string text =
      "[node]\n"
      "name = \"ugv1\"\n"
      "\n"
      "[fusion]\n"
      "threshold = 0.5\n"
      "rule = \"maxx\"\n";
  const auto result = parse_config(text, "ugvwatch.toml");
  REQUIRE_FALSE(result.ok());
  CHECK(result.error_text() ==
        "ugvwatch.toml:6: fusion.rule: \"maxx\" is not one of \"max\", \"mean\", \"bayes\"");
}

TEST_CASE("config: unknown key is named with its line and a suggestion", "[config]") {
  const std::string text = "[laser]\nintensities = true\nadress = \"tcp://10.0.0.2:10940\"\n";
  check_error(text, "adress", "laser.adress", "unknown key; did you mean laser.address?");
}

TEST_CASE("config: unknown key without a close match", "[config]") {
  const std::string text = "[camera]\n\nwhite_balance = 3\n";
  check_error(text, "white_balance", "camera.white_balance", "unknown key");
}

TEST_CASE("config: unknown section", "[config]") {
  const std::string text = "[node]\nname = \"a\"\n[fusoin]\nrule = \"max\"\n";
  check_error(text, "[fusoin]", "fusoin", "unknown section [fusoin]; did you mean [fusion]?");
}

TEST_CASE("config: a key outside any section", "[config]") {
  const std::string text = "name = \"ugv1\"\n";
  const auto error = only_error(text);
  CHECK(error.where == "ugvwatch.toml:1");
  CHECK(error.key == "name");
  CHECK_THAT(error.message, Catch::StartsWith("a setting outside any section"));
}

TEST_CASE("config: a section that is not a table", "[config]") {
  check_error("fusion = 3\n", "fusion", "fusion", "expected a table [fusion], got an integer (3)");
}

TEST_CASE("config: wrong types", "[config]") {
  check_error("[fusion]\nthreshold = \"high\"\n", "threshold", "fusion.threshold",
              "expected a number, got a string (\"high\")");
  check_error("[pipeline]\nworkers = 2.5\n", "workers", "pipeline.workers",
              "expected an integer, got a floating-point number (2.5)");
  check_error("[alarm]\nsend_empty = \"yes\"\n", "send_empty", "alarm.send_empty",
              "expected true or false, got a string (\"yes\")");
  check_error(
      "[camera]\nbackend = 1394\n", "backend", "camera.backend",
      "expected one of \"dc1394\", \"aravis\", \"v4l2\", \"replay\", \"none\", got an integer (1394)");
  check_error("[vision]\nroi = 3.0\n", "roi", "vision.roi",
              "expected an array of 2 numbers [height, width] (m), got a floating-point number (3.0)");
  check_error("[node]\nname = 7\n", "name", "node.name", "expected a string, got an integer (7)");
}

TEST_CASE("config: an integer is accepted where a number is expected", "[config]") {
  const auto result = parse_config("[replay]\nspeed = 2\n", "ugvwatch.toml");
  REQUIRE(result.ok());
  CHECK(result.value().replay.speed == 2.0);
}

TEST_CASE("config: out-of-range values", "[config]") {
  check_error("[fusion]\nthreshold = 1.5\n", "threshold", "fusion.threshold",
              "1.5 is not in the range [0, 1]");
  check_error("[pipeline]\nworkers = 0\n", "workers", "pipeline.workers", "0 is not in the range [1, 64]");
  check_error("[segmentation]\njump_distance = 0.0\n", "jump_distance", "segmentation.jump_distance",
              "0 is not in the range (0, 10]");
  check_error("[vision]\ntrue_negative_rate = 1.0\n", "true_negative_rate", "vision.true_negative_rate",
              "1 is not in the range (0, 1)");
  check_error("[laser]\nlast_step = 10000\n", "last_step", "laser.last_step",
              "10000 is not in the range [0, 9999]");
  check_error("[segmentation]\nvehicle_mask = [[-120.0, -130.0, 0.8]]\n", "vehicle_mask",
              "segmentation.vehicle_mask[0]",
              "bearings must satisfy -180 <= min < max <= 180 (degrees, 0 ahead, positive left)");
  check_error("[segmentation]\nvehicle_mask = [[-135.0, -125.0, 0.0]]\n", "vehicle_mask",
              "segmentation.vehicle_mask[0]", "max_range_m must be in (0, 100]");
  check_error("[segmentation]\nvehicle_mask = [[-135.0, -125.0]]\n", "vehicle_mask",
              "segmentation.vehicle_mask[0]",
              "expected 3 numbers [min_bearing_deg, max_bearing_deg, max_range_m], got 2");
  check_error("[fusion]\nthreshold = nan\n", "threshold", "fusion.threshold", "nan is not a finite number");
}

TEST_CASE("config: an element of an array out of range names the element", "[config]") {
  const std::string text = "[vision]\nwindow_px = [128,\n 8]\n";
  check_error(text, " 8]", "vision.window_px[1]", "8 is not in the range [16, 1024]");
}

TEST_CASE("config: bad enumeration values", "[config]") {
  check_error("[camera]\nbackend = \"usb\"\n", "backend", "camera.backend",
              "\"usb\" is not one of \"dc1394\", \"aravis\", \"v4l2\", \"replay\", \"none\"");
  check_error("[pipeline]\nshed_policy = \"panic\"\n", "shed_policy", "pipeline.shed_policy",
              "\"panic\" is not one of \"drop_oldest\", \"drop_newest\", \"laser_only\"");
  check_error("[node]\nlog_level = \"verbose\"\n", "log_level", "node.log_level",
              "\"verbose\" is not one of \"trace\", \"debug\", \"info\", \"warning\", \"error\", "
              "\"critical\", \"off\"");
  check_error("[camera]\nexposure = \"manual\"\n", "exposure", "camera.exposure",
              "\"manual\" is neither \"auto\" nor a number");
}

TEST_CASE("config: bad laser addresses", "[config]") {
  check_error("[laser]\naddress = \"tcp://192.168.0.10\"\n", "address", "laser.address",
              "\"tcp://192.168.0.10\" has no port (expected tcp://HOST:PORT)");
  check_error("[laser]\naddress = \"udp://192.168.0.10:10940\"\n", "address", "laser.address",
              "\"udp://192.168.0.10:10940\": unsupported scheme \"udp\" (expected tcp://HOST:PORT or "
              "serial:///dev/DEVICE)");
  check_error("[laser]\naddress = \"192.168.0.10:10940\"\n", "address", "laser.address",
              "\"192.168.0.10:10940\" does not start with \"tcp://\" or \"serial://\" (expected "
              "tcp://HOST:PORT or serial:///dev/DEVICE)");
  check_error("[laser]\naddress = \"tcp://192.168.0.300:10940\"\n", "address", "laser.address",
              "\"192.168.0.300\" is not a valid IPv4 address");
  check_error("[laser]\naddress = \"tcp://::1:10940\"\n", "address", "laser.address",
              "\"tcp://::1:10940\": an IPv6 address must be written in brackets, e.g. [::1]:5600");
}

TEST_CASE("config: bad alarm destinations name the element and its line", "[config]") {
  const std::string text =
      "[alarm]\n"
      "destinations = [\n"
      "  \"127.0.0.1:5600\",\n"
      "  \"10.0.0.1\",\n"
      "]\n";
  check_error(text, "\"10.0.0.1\"", "alarm.destinations[1]", "\"10.0.0.1\" has no port (expected HOST:PORT)");
  check_error("[alarm]\ndestinations = [\"[fe80::zz]:5600\"]\n", "destinations", "alarm.destinations[0]",
              "\"fe80::zz\" is not a valid IPv6 address");
  check_error("[alarm]\ndestinations = [\"127.0.0.1:0\"]\n", "destinations", "alarm.destinations[0]",
              "\"127.0.0.1:0\": port \"0\" is not a number from 1 to 65535");
  check_error("[alarm]\ndestinations = [\"a:1\", \"a:1\"]\n", "destinations", "alarm.destinations[1]",
              "\"a:1\" is listed twice");
  check_error("[alarm]\ndestinations = []\n", "destinations", "alarm.destinations",
              "at least one destination is needed (alarms would go nowhere)");
  check_error("[alarm]\ndestinations = [5600]\n", "destinations", "alarm.destinations[0]",
              "expected a string \"HOST:PORT\", got an integer (5600)");
}

TEST_CASE("config: a non-orthonormal rotation is refused", "[config]") {
  const std::string text =
      "[calibration]\n"
      "fx = 700.0\n"
      "rotation = [1.0, 0.0, 0.0,  0.0, 1.0, 0.0,  0.0, 0.0, 1.001]\n";
  const auto error = only_error(text);
  CHECK(error.where == where("ugvwatch.toml", line_of(text, "rotation")));
  CHECK(error.key == "calibration.rotation");
  // |R^T R - I| is largest at (2, 2): 1.001^2 - 1 = 0.002001, printed to 3 digits.
  CHECK(error.message ==
        "not orthonormal: the largest element of |R^T R - I| is 0.002 (at most 1e-06 allowed)");
}

TEST_CASE("config: a rotation within 1e-6 of orthonormal is accepted, a reflection is not", "[config]") {
  // A rotation about z by 30 degrees, written to 9 decimals as a calibration tool would print it.
  const std::string text =
      "[calibration]\n"
      "rotation = [0.866025404, -0.5, 0.0,  0.5, 0.866025404, 0.0,  0.0, 0.0, 1.0]\n";
  const auto result = parse_config(text, "ugvwatch.toml");
  INFO(result.error_text());
  REQUIRE(result.ok());
  CHECK(result.value().calibration.rotation[1] == -0.5);

  check_error("[calibration]\nrotation = [1.0, 0.0, 0.0,  0.0, -1.0, 0.0,  0.0, 0.0, 1.0]\n", "rotation",
              "calibration.rotation",
              "determinant is -1: a reflection, not a rotation (check the sign of one axis)");
  check_error("[calibration]\nrotation = [1.0, 0.0, 0.0]\n", "rotation", "calibration.rotation",
              "expected 9 numbers (3x3, row-major), got 3");
}

TEST_CASE("config: alarm zone: unknown member, empty rectangle, table form", "[config]") {
  check_error("[alarm]\nzone = { x_min = 0.0, x_mx = 3.0 }\n", "zone", "alarm.zone.x_mx",
              "unknown key; did you mean alarm.zone.x_max?");
  check_error("[alarm]\nzone = { x_min = 5.0, x_max = 1.0 }\n", "zone", "alarm.zone",
              "empty zone: need x_min < x_max and y_min < y_max, got x 5..1, y -5..5");
  const auto result = parse_config("[alarm.zone]\nx_max = 20.0\ny_min = -2.5\n", "ugvwatch.toml");
  INFO(result.error_text());
  REQUIRE(result.ok());
  const auto& zone = result.value().alarm.zone;
  CHECK(zone == AlarmZone{0.0, 20.0, -2.5, 5.0});
}

TEST_CASE("config: settings that contradict each other", "[config]") {
  check_error("[laser]\nfirst_step = 900\nlast_step = 100\n", "first_step", "laser.first_step",
              "900 is greater than laser.last_step (100)");
  // Only one of the two written: the error is placed at it.
  check_error("[laser]\n\nreconnect_backoff_max_ms = 50\n", "reconnect_backoff_max_ms",
              "laser.reconnect_backoff_max_ms", "50 is less than laser.reconnect_backoff_min_ms (100)");
  check_error("[alarm]\nconfirm_hits = 4\nconfirm_scans = 3\n", "confirm_hits", "alarm.confirm_hits",
              "4 is greater than alarm.confirm_scans (3): hits are counted among those scans");
  check_error("[alarm]\nconfirm_hits = 2\n", "confirm_hits", "alarm.confirm_hits",
              "2 is greater than alarm.confirm_scans (1): hits are counted among those scans");
  check_error("[alarm]\nconfirm_radius = 0.0\n", "confirm_radius", "alarm.confirm_radius",
              "0 is not in the range (0, 10]");
  check_error("[vision]\nroi = [1.8, 0.9]\n", "roi", "vision.roi",
              "1.8 x 0.9 m is smaller than vision.min_window (2 x 1 m)");
  check_error("[vision]\nmin_window = [2.0, 1.6]\n", "min_window", "vision.min_window",
              "2 x 1.6 m does not fit in vision.roi (3 x 1.5 m)");
  check_error(
      "[vision]\nwindow_px = [96, 48]\n", "window_px", "vision.window_px",
      "[96, 48] does not fit vision.model = \"default\" (OpenCV's people detector uses [128, 64] windows)");
  const auto own_model =
      parse_config("[vision]\nmodel = \"people-96x48.yml\"\nwindow_px = [96, 48]\n", "u.toml");
  CHECK(own_model.ok());
  check_error("[vision]\nwindow_px = [100, 48]\n", "window_px", "vision.window_px",
              "[100, 48] is not a multiple of the 8 px HOG block stride");
  check_error("[vision]\nstride_px = 12\n", "stride_px", "vision.stride_px",
              "12 is not a multiple of the 8 px HOG block stride");
  check_error("[camera]\nwidth = 320\n", "width", "camera.width",
              "320 is less than calibration.cx (376): the calibration is for another image size");
  check_error("[calibration]\ncy = 481.0\n", "cy", "calibration.cy",
              "481 lies outside the image (camera.height = 480)");
  check_error("[camera]\nbackend = \"replay\"\n", "backend", "camera.backend",
              "\"replay\" needs replay.directory (the recording to play)");
}

TEST_CASE("config: a syntax error names its line", "[config]") {
  const std::string text = "[node]\nname = \"ugv1\"\n[fusion]\nrule = max\n";
  const auto error = only_error(text);
  CHECK(error.where == where("ugvwatch.toml", line_of(text, "rule = max")));
  CHECK(error.key.empty());
  CHECK_THAT(error.message, Catch::StartsWith("TOML syntax error: "));
}

TEST_CASE("config: all errors are collected, in the order of the file", "[config]") {
  const std::string text =
      "[node]\n"
      "name = \"has space\"\n"
      "[laser]\n"
      "adress = \"x\"\n"
      "cluster = 0\n"
      "[fusion]\n"
      "rule = \"maxx\"\n"
      "threshold = -1\n"
      "[alarm]\n"
      "destinations = [\"nohost\"]\n";
  const auto result = parse_config(text, "ugvwatch.toml");
  REQUIRE_FALSE(result.ok());
  const auto& errors = result.errors();
  REQUIRE(errors.size() == 6);
  CHECK(errors[0].where == where("ugvwatch.toml", line_of(text, "has space")));
  CHECK(errors[0].key == "node.name");
  CHECK(errors[1].key == "laser.adress");
  CHECK(errors[1].where == where("ugvwatch.toml", line_of(text, "adress")));
  CHECK(errors[2].key == "laser.cluster");
  CHECK(errors[2].where == where("ugvwatch.toml", line_of(text, "cluster")));
  CHECK(errors[3].key == "fusion.rule");
  CHECK(errors[4].key == "fusion.threshold");
  CHECK(errors[4].where == where("ugvwatch.toml", line_of(text, "threshold")));
  CHECK(errors[5].key == "alarm.destinations[0]");
  CHECK(errors[5].where == where("ugvwatch.toml", line_of(text, "nohost")));
}

TEST_CASE("config: bytes that are not UTF-8 are a syntax error, not an exception", "[config]") {
  const std::string text = "[node]\nname = \"ugv\xff\"\n";
  const auto error = only_error(text);
  CHECK(error.where == "ugvwatch.toml:2");
  CHECK_THAT(error.message, Catch::StartsWith("TOML syntax error: "));
}

TEST_CASE("config: a key given twice is a syntax error at the second", "[config]") {
  const std::string text = "[fusion]\nrule = \"max\"\nrule = \"mean\"\n";
  const auto error = only_error(text);
  CHECK(error.where == "ugvwatch.toml:3");
}
