// The real driver on the serial transport, against the simulated sensor on a real pseudo-terminal
// behind a stable link (as /dev/serial/by-id names a USB scanner): streaming, another geometry,
// the device unplugged and back on a new pty, absent at start, silent. Delivered scans are checked
// value by value against what was sent, and their stamps against the sensor's own scan starts.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "support/pattern_source.hpp"
#include "support/scan_collector.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using testing::ScanCollector;

namespace {

// A link path of this test's own, removed at the end.
struct LinkPath {
  testing::TempDir dir;
  fs::path path = dir / "pty";
};

struct SerialRig {
  LinkPath link;
  std::unique_ptr<sim::SimulatedSensor> sensor;
  ScanCollector collected;
  std::mutex mutex;
  std::vector<std::string> down_reasons;
  std::unique_ptr<hokuyo::HokuyoDriver> driver;

  explicit SerialRig(sim::SimulatedSensorOptions sensor_options = {}, hokuyo::HokuyoDriverOptions driver_options = {},
                     bool start_sensor = true) {
    sensor_options.pty_link = link.path.string();
    sensor = std::make_unique<sim::SimulatedSensor>(sensor_options, std::make_unique<testing::PatternSource>());
    if (start_sensor) sensor->start();
    driver_options.device = link.path.string();
    driver_options.backoff_min = 20ms;
    driver_options.backoff_max = 200ms;
    driver = std::make_unique<hokuyo::HokuyoDriver>(
        driver_options, [this](const Scan& s) { collected.add(s); },
        [this](SensorState st, std::string_view reason) {
          {
            std::lock_guard lock(mutex);
            if (st == SensorState::down) down_reasons.emplace_back(reason);
          }
          collected.add_state(st);
        });
  }
  ~SerialRig() {
    driver->stop();
    sensor->stop();
  }
  std::vector<std::string> reasons() {
    std::lock_guard lock(mutex);
    return down_reasons;
  }
};

// The index of the scan the sensor sent, from its device time (the clock starts at 0 at boot).
std::uint64_t scan_index(const Scan& scan, std::int64_t period_ns) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(scan.device_ms) * 1e6 / static_cast<double>(period_ns)));
}

// Every value is what the pattern source sent for that scan, at that step.
bool matches_sent(const Scan& scan, std::uint64_t index) {
  for (std::size_t i = 0; i < scan.ranges_mm.size(); ++i) {
    const auto step = static_cast<std::size_t>(scan.geometry.first_step) + i;
    if (scan.ranges_mm[i] != testing::pattern_range(index, step)) return false;
  }
  return true;
}

void check_stream(const std::vector<Scan>& scans, const sim::SimulatedSensor& sensor, std::size_t steps) {
  REQUIRE_FALSE(scans.empty());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    INFO("scan " << i);
    CHECK(scans[i].seq == i);
    CHECK(scans[i].ranges_mm.size() == steps);
    CHECK(matches_sent(scans[i], scan_index(scans[i], sensor.scan_period_ns())));
    if (i > 0) {
      CHECK(scans[i].device_ms > scans[i - 1].device_ms);
      CHECK(scans[i].host_ns > scans[i - 1].host_ns);
    }
  }
}

// Median |host_ns - the sensor's own start of that scan|.
std::int64_t median_stamp_error_ns(const std::vector<Scan>& scans, const sim::SimulatedSensor& sensor) {
  std::vector<std::int64_t> errors;
  for (const auto& s : scans)
    errors.push_back(std::abs(s.host_ns - sensor.scan_start_realtime_ns(scan_index(s, sensor.scan_period_ns()))));
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2), errors.end());
  return errors[errors.size() / 2];
}

// A 1024-step Hokuyo of 0.35 deg: PP says AMIN 128, AMAX 895, 7.5 Hz.
sim::SimulatedSensorOptions urg_1024() {
  sim::SimulatedSensorOptions o;
  o.sensor = sim::steps_1024_parameters();
  return o;
}

}  // namespace

TEST_CASE("serial: the driver streams from the simulated sensor on a pty behind a link", "[hokuyo][serial]") {
  SerialRig rig;
  REQUIRE(fs::is_symlink(rig.link.path));
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(40, 5s));
  const auto scans = rig.collected.scans();
  check_stream(scans, *rig.sensor, 1081);
  CHECK(rig.driver->state() == SensorState::ok);
  CHECK(rig.driver->counters().dropped_scans == 0);
  CHECK(rig.driver->counters().connections == 1);
  // The stamps are the scans' starts as the sensor had them, not the bytes' arrival.
  CHECK(median_stamp_error_ns(scans, *rig.sensor) < 2'000'000);
}

TEST_CASE("serial: ME intensities and a partial window, as on TCP", "[hokuyo][serial]") {
  hokuyo::HokuyoDriverOptions options;
  options.request.intensities = true;
  options.steps.first = 100;
  options.steps.last = 199;
  SerialRig rig({}, options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(5, 5s));
  const auto scans = rig.collected.scans();
  check_stream(scans, *rig.sensor, 100);
  for (const auto& s : scans) {
    REQUIRE(s.intensities.size() == 100);
    const auto index = scan_index(s, rig.sensor->scan_period_ns());
    CHECK(s.intensities[0] == testing::pattern_intensity(index, 100));
    CHECK(s.intensities[99] == testing::pattern_intensity(index, 199));
  }
}

TEST_CASE("serial: a 1024-step scanner streams its own AMIN..AMAX, 768 steps", "[hokuyo][serial]") {
  SerialRig rig(urg_1024());
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(6, 5s));
  const auto scans = rig.collected.scans();
  check_stream(scans, *rig.sensor, 768);
  for (const auto& s : scans) {
    CHECK(s.geometry.first_step == 128);
    CHECK(s.geometry.angle_increment_rad == Approx(2 * M_PI / 1024));
  }
  CHECK(median_stamp_error_ns(scans, *rig.sensor) < 2'000'000);
}

TEST_CASE("serial: unplugged, then back a second later on a new pty: the link is followed, the stream goes on",
          "[hokuyo][serial][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.disconnect_after = 30;
  options.faults.replug_ms = 1000;
  SerialRig rig(options);
  const auto first_pty = rig.sensor->pty_name();
  REQUIRE_FALSE(first_pty.empty());
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(30, 5s));
  // Unplugged: the link is gone, the driver is down and keeps trying to reopen it.
  CHECK(rig.collected.wait_for_state(SensorState::down, 2s));
  REQUIRE(rig.collected.wait_for(50, 6s));
  const auto scans = rig.collected.scans();
  check_stream(scans, *rig.sensor, 1081);
  // Back under the same link, but another device node.
  const auto second_pty = rig.sensor->pty_name();
  CHECK_FALSE(second_pty.empty());
  CHECK(second_pty != first_pty);
  CHECK(fs::read_symlink(rig.link.path).string() == second_pty);
  const auto c = rig.driver->counters();
  CHECK(c.connections == 2);
  CHECK(c.connect_failures >= 2);  // opens tried while the device was away
  const auto reasons = rig.reasons();
  CHECK(std::any_of(reasons.begin(), reasons.end(),
                    [](const std::string& r) { return r.find("unplugged?") != std::string::npos; }));
  CHECK(std::any_of(reasons.begin(), reasons.end(),
                    [](const std::string& r) { return r.find("is not there") != std::string::npos; }));
  // A second away, yet the stamps go on at the device's pace.
  for (std::size_t i = 1; i < scans.size(); ++i) {
    const auto device_gap_ms = scans[i].device_ms - scans[i - 1].device_ms;
    const auto host_gap_ms = (scans[i].host_ns - scans[i - 1].host_ns) / 1'000'000;
    CHECK(std::abs(device_gap_ms - host_gap_ms) < 5);
  }
  CHECK(median_stamp_error_ns(scans, *rig.sensor) < 2'000'000);
  CHECK(rig.driver->state() == SensorState::ok);
}

TEST_CASE("serial: no device at start: down naming it, reopened with back-off until it appears",
          "[hokuyo][serial][fault]") {
  SerialRig rig({}, {}, /*start_sensor=*/false);
  rig.driver->start();
  std::this_thread::sleep_for(500ms);
  CHECK(rig.driver->counters().connect_failures >= 2);
  // Back-off, not a tight loop: 20, 40, 80, 160, 200 ms... at most a handful of tries in 0.5 s.
  CHECK(rig.driver->counters().connect_failures <= 8);
  CHECK(rig.driver->state() == SensorState::down);
  const auto reasons = rig.reasons();
  REQUIRE_FALSE(reasons.empty());
  CHECK_THAT(reasons.back(), Catch::Contains("serial device " + rig.link.path.string() + " is not there"));
  rig.sensor->start();
  REQUIRE(rig.collected.wait_for(10, 5s));
  check_stream(rig.collected.scans(), *rig.sensor, 1081);
}

TEST_CASE("serial: a path that is no serial device is refused with the reason", "[hokuyo][serial][fault]") {
  LinkPath file;
  std::ofstream(file.path) << "not a tty\n";
  hokuyo::HokuyoDriverOptions options;
  options.device = file.path.string();
  options.backoff_min = 20ms;
  options.backoff_max = 50ms;
  std::mutex mutex;
  std::string reason;
  hokuyo::HokuyoDriver driver(options, [](const Scan&) {}, [&](SensorState, std::string_view r) {
    std::lock_guard lock(mutex);
    reason = r;
  });
  driver.start();
  std::this_thread::sleep_for(200ms);
  driver.stop();
  std::lock_guard lock(mutex);
  CHECK_THAT(reason, Catch::Contains(file.path.string() + " is not a serial device") ||
                         Catch::Contains("driver stopped"));
  CHECK(driver.counters().connect_failures >= 1);
  CHECK(driver.counters().connections == 0);
}

TEST_CASE("serial: a silent device goes stale, then is reopened and streams again", "[hokuyo][serial][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.stall_after = 10;
  options.faults.stall_ms = 1500;
  hokuyo::HokuyoDriverOptions driver_options;
  driver_options.stale_after = 200ms;
  driver_options.stall_timeout = 600ms;
  SerialRig rig(options, driver_options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(25, 8s));
  check_stream(rig.collected.scans(), *rig.sensor, 1081);
  const auto states = rig.collected.states();
  CHECK(std::find(states.begin(), states.end(), SensorState::stale) != states.end());
  CHECK(std::find(states.begin(), states.end(), SensorState::down) != states.end());
  CHECK(rig.driver->counters().stalls >= 1);
  CHECK(rig.driver->counters().connections >= 2);
  CHECK(rig.driver->state() == SensorState::ok);
}

TEST_CASE("serial: intensities asked of a scanner without ME: one clear error, retried at the slowest back-off",
          "[hokuyo][serial][fault]") {
  auto sensor_options = urg_1024();
  sensor_options.sensor.model = "URG-04LX-UG01";
  sensor_options.has_intensities = false;
  hokuyo::HokuyoDriverOptions options;
  options.request.intensities = true;
  SerialRig rig(sensor_options, options);
  rig.driver->start();
  std::this_thread::sleep_for(600ms);
  CHECK(rig.collected.scans().empty());
  CHECK(rig.driver->state() == SensorState::down);
  const auto reasons = rig.reasons();
  REQUIRE_FALSE(reasons.empty());
  CHECK_THAT(reasons.back(), Catch::Contains("ME (ranges and intensities) refused") &&
                                 Catch::Contains("URG-04LX-UG01") &&
                                 Catch::Contains("set laser.intensities = false"));
  // Retried at the slowest back-off (200 ms here), not in a tight loop.
  CHECK(rig.driver->counters().connections <= 4);
}

TEST_CASE("serial: stop() returns promptly while the device is away", "[hokuyo][serial]") {
  SerialRig rig({}, {}, /*start_sensor=*/false);
  rig.driver->start();
  std::this_thread::sleep_for(100ms);
  const auto t0 = std::chrono::steady_clock::now();
  rig.driver->stop();
  CHECK(std::chrono::steady_clock::now() - t0 < 500ms);
  CHECK(rig.driver->state() == SensorState::down);
}
