// The real driver against the simulated sensor over loopback TCP: every fault of the SCIP stream
// the driver must survive. Delivered scans are checked value by value against what was sent.
#include <catch2/catch.hpp>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "support/pattern_source.hpp"
#include "support/scan_collector.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
using testing::ScanCollector;

namespace {

struct Rig {
  std::unique_ptr<sim::SimulatedSensor> sensor;
  ScanCollector collected;
  std::unique_ptr<hokuyo::HokuyoDriver> driver;

  explicit Rig(sim::SimulatedSensorOptions sensor_options = {}, hokuyo::HokuyoDriverOptions driver_options = {},
               bool start_sensor = true) {
    sensor = std::make_unique<sim::SimulatedSensor>(sensor_options, std::make_unique<testing::PatternSource>());
    if (start_sensor) sensor->start();
    driver_options.host = "127.0.0.1";
    if (start_sensor) driver_options.port = sensor->port();
    driver_options.backoff_min = 20ms;
    driver_options.backoff_max = 200ms;
    driver = std::make_unique<hokuyo::HokuyoDriver>(
        driver_options, [this](const Scan& s) { collected.add(s); },
        [this](SensorState st, std::string_view) { collected.add_state(st); });
  }
  ~Rig() {
    driver->stop();
    sensor->stop();
  }
};

void check_stream_integrity(const std::vector<Scan>& scans) {
  REQUIRE_FALSE(scans.empty());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    INFO("scan " << i);
    CHECK(scans[i].seq == i);
    CHECK(scans[i].ranges_mm.size() == 1081);
    CHECK(testing::matches_pattern(scans[i]));
    if (i > 0) {
      CHECK(scans[i].device_ms > scans[i - 1].device_ms);
      CHECK(scans[i].host_ns > scans[i - 1].host_ns);
    }
  }
}

}  // namespace

TEST_CASE("driver streams scans from the simulated sensor", "[hokuyo][socket]") {
  Rig rig;
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(40, 5s));
  const auto scans = rig.collected.scans();
  check_stream_integrity(scans);
  for (std::size_t i = 1; i < scans.size(); ++i) {
    // Consecutive scans of one stream: exactly one scan period apart on the device clock.
    const auto index_gap = static_cast<std::int64_t>(testing::pattern_index(scans[i]) -
                                                     testing::pattern_index(scans[i - 1]));
    CHECK(scans[i].device_ms - scans[i - 1].device_ms == 25 * index_gap);
  }
  const auto& g = scans.back().geometry;
  CHECK(g.first_step == 0);
  CHECK(g.angle_increment_rad == Approx(2 * M_PI / 1440));
  CHECK(g.max_range_mm == 60000);
  CHECK(rig.driver->state() == SensorState::ok);
  // The scan starts one period before its reply completes; the stamp must say so, not the arrival.
  for (const auto& s : scans) {
    CHECK(s.received_ns - s.host_ns > 15'000'000);
    CHECK(s.received_ns - s.host_ns < 40'000'000);
  }
  CHECK(rig.driver->counters().dropped_scans == 0);
}

TEST_CASE("intensities are decoded from ME", "[hokuyo][socket]") {
  hokuyo::HokuyoDriverOptions options;
  options.request.intensities = true;
  Rig rig({}, options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(10, 5s));
  const auto scans = rig.collected.scans();
  check_stream_integrity(scans);
  CHECK(scans[0].intensities.size() == 1081);
}

TEST_CASE("partial window, clustered request", "[hokuyo][socket]") {
  hokuyo::HokuyoDriverOptions options;
  options.steps.first = 100;
  options.steps.last = 199;
  options.request.cluster = 1;
  Rig rig({}, options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(5, 5s));
  const auto scans = rig.collected.scans();
  CHECK(scans[0].ranges_mm.size() == 100);
  CHECK(scans[0].geometry.first_step == 100);
}

namespace {
// A 1024-step Hokuyo of 0.35 deg: PP says AMIN 128, AMAX 895, 7.5 Hz.
sim::SimulatedSensorOptions urg_1024() {
  sim::SimulatedSensorOptions o;
  o.sensor = sim::steps_1024_parameters();
  return o;
}
}  // namespace

TEST_CASE("steps left unset are the sensor's own: AMIN..AMAX of its PP reply", "[hokuyo][socket]") {
  Rig rig(urg_1024());
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(4, 5s));
  const auto scans = rig.collected.scans();
  for (const auto& scan : scans) {
    CHECK(scan.ranges_mm.size() == 768);
    CHECK(scan.geometry.first_step == 128);
    CHECK(scan.geometry.angle_increment_rad == Approx(2 * M_PI / 1024));
    CHECK(scan.geometry.scan_period_ns == 60'000'000'000LL / 450);
  }
  // Step 512 (value 384) looks straight ahead; the first value at -135 deg.
  CHECK(scans[0].geometry.bearing_rad(384) == Approx(0.0).margin(1e-12));
  CHECK(scans[0].geometry.bearing_rad(0) == Approx(-135.0 * M_PI / 180.0));
  for (std::size_t i = 1; i < scans.size(); ++i) {
    const auto gap = scans[i].device_ms - scans[i - 1].device_ms;
    CHECK(gap >= 133);
    CHECK(gap <= 134);
  }
  CHECK(rig.driver->counters().dropped_scans == 0);
}

TEST_CASE("steps outside the sensor's PP range: down with a reason naming PP, no stream command", "[hokuyo][socket][fault]") {
  auto sensor_options = urg_1024();
  hokuyo::HokuyoDriverOptions options;
  options.steps.first = 0;
  options.steps.last = 1080;
  auto sensor = std::make_unique<sim::SimulatedSensor>(sensor_options, std::make_unique<testing::PatternSource>());
  sensor->start();
  options.host = "127.0.0.1";
  options.port = sensor->port();
  options.backoff_min = 20ms;
  options.backoff_max = 2000ms;
  std::mutex mutex;
  std::vector<std::string> reasons;
  std::size_t scans = 0;
  hokuyo::HokuyoDriver driver(
      options, [&](const Scan&) { ++scans; },
      [&](SensorState st, std::string_view reason) {
        std::lock_guard lock(mutex);
        if (st == SensorState::down) reasons.emplace_back(reason);
      });
  driver.start();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard lock(mutex);
      if (!reasons.empty() && reasons.back().find("AMIN") != std::string::npos) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(500ms);
  driver.stop();
  sensor->stop();
  std::lock_guard lock(mutex);
  REQUIRE_FALSE(reasons.empty());
  const auto pp = std::find_if(reasons.begin(), reasons.end(),
                               [](const std::string& r) { return r.find("AMIN 128, AMAX 895") != std::string::npos; });
  REQUIRE(pp != reasons.end());
  CHECK_THAT(*pp, Catch::Contains("steps 0..1080 requested"));
  CHECK(scans == 0);
  CHECK(driver.counters().connections == 1);  // a request the sensor cannot serve is retried at the slowest back-off
}

TEST_CASE("corrupt checksums are dropped, never delivered", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.bad_checksum_every = 4;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(30, 5s));
  check_stream_integrity(rig.collected.scans());
  CHECK(rig.driver->counters().dropped_scans >= 7);
  CHECK(rig.sensor->counters().corrupted_scans >= 7);
}

TEST_CASE("garbage bytes between replies: the stream resynchronises", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.garbage_every = 5;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(30, 5s));
  check_stream_integrity(rig.collected.scans());
  CHECK(rig.driver->counters().dropped_scans >= 4);
}

TEST_CASE("truncated replies are dropped and the stream goes on", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.truncate_every = 6;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(30, 5s));
  check_stream_integrity(rig.collected.scans());
  CHECK(rig.driver->counters().dropped_scans >= 4);
}

TEST_CASE("replies split into small writes decode identically", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.split_writes = true;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(30, 6s));
  check_stream_integrity(rig.collected.scans());
  CHECK(rig.driver->counters().dropped_scans == 0);
}

TEST_CASE("a dropped connection is redone and the stream continues", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.disconnect_after = 10;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(35, 8s));
  check_stream_integrity(rig.collected.scans());
  CHECK(rig.driver->counters().connections >= 3);
  CHECK(rig.collected.wait_for_state(SensorState::down, 1s));
}

TEST_CASE("a stalled stream goes stale, then is restarted", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.stall_after = 10;
  options.faults.stall_ms = 5000;
  hokuyo::HokuyoDriverOptions driver_options;
  driver_options.stale_after = 200ms;
  driver_options.stall_timeout = 600ms;
  Rig rig(options, driver_options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(15, 8s));
  check_stream_integrity(rig.collected.scans());
  const auto states = rig.collected.states();
  CHECK(std::find(states.begin(), states.end(), SensorState::stale) != states.end());
  CHECK(std::find(states.begin(), states.end(), SensorState::down) != states.end());
  CHECK(rig.driver->counters().stalls >= 1);
  CHECK(rig.driver->state() == SensorState::ok);
}

TEST_CASE("a sensor reboot restarts its clock, device_ms keeps increasing", "[hokuyo][socket][fault]") {
  sim::SimulatedSensorOptions options;
  options.faults.reboot_after = 12;
  options.faults.boot_ms = 300;
  options.clock.initial_ms = 5'000'000;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(30, 8s));
  const auto scans = rig.collected.scans();
  check_stream_integrity(scans);
  CHECK(rig.sensor->counters().reboots >= 1);
  // After the reboot the sensor's counter restarted near 0, yet the unwrapped value and the host
  // stamps continue: the gap on the device axis matches the gap in host time.
  for (std::size_t i = 1; i < scans.size(); ++i) {
    const auto device_gap_ms = scans[i].device_ms - scans[i - 1].device_ms;
    const auto host_gap_ms = (scans[i].host_ns - scans[i - 1].host_ns) / 1'000'000;
    CHECK(std::abs(device_gap_ms - host_gap_ms) < 30);
  }
}

TEST_CASE("the 24-bit timestamp wrap is unwrapped", "[hokuyo][socket]") {
  sim::SimulatedSensorOptions options;
  options.clock.initial_ms = (1u << 24) - 400;  // wraps after 16 scans
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(40, 5s));
  const auto scans = rig.collected.scans();
  check_stream_integrity(scans);
  CHECK(scans.back().device_ms > (std::int64_t{1} << 24));
  for (std::size_t i = 1; i < scans.size(); ++i) CHECK(scans[i].device_ms - scans[i - 1].device_ms < 200);
}

TEST_CASE("connection refused: back-off until the sensor appears", "[hokuyo][socket][fault]") {
  // Learn a free port, then leave it closed.
  std::uint16_t port = 0;
  {
    sim::SimulatedSensor probe({}, std::make_unique<testing::PatternSource>());
    probe.start();
    port = probe.port();
    probe.stop();
  }
  sim::SimulatedSensorOptions sensor_options;
  sensor_options.port = port;
  hokuyo::HokuyoDriverOptions driver_options;
  driver_options.port = port;
  Rig rig(sensor_options, driver_options, /*start_sensor=*/false);
  rig.driver->start();
  std::this_thread::sleep_for(400ms);
  CHECK(rig.driver->counters().connect_failures >= 2);
  CHECK(rig.driver->state() == SensorState::down);
  CHECK(rig.collected.scans().empty());
  rig.sensor->start();
  REQUIRE(rig.collected.wait_for(10, 5s));
  check_stream_integrity(rig.collected.scans());
}

TEST_CASE("a sensor without time sync still streams, stamped from arrival", "[hokuyo][socket]") {
  sim::SimulatedSensorOptions options;
  options.faults.refuse_time_sync = true;
  Rig rig(options);
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(10, 5s));
  const auto scans = rig.collected.scans();
  check_stream_integrity(scans);
  for (const auto& s : scans) CHECK(std::abs(s.received_ns - 25'000'000 - s.host_ns) < 10'000'000);
}

TEST_CASE("host stamps track the real scan start within a few milliseconds", "[hokuyo][socket]") {
  Rig rig;
  rig.driver->start();
  REQUIRE(rig.collected.wait_for(20, 5s));
  const auto scans = rig.collected.scans();
  // The truth is when the sensor itself started each scan, not when the test started the rig:
  // starting threads can take tens of milliseconds on a loaded (or sanitized) machine.
  for (const auto& s : scans) {
    CHECK(std::abs(s.host_ns - rig.sensor->scan_start_realtime_ns(testing::pattern_index(s))) < 5'000'000);
  }
}
