// End to end: the simulated UTM-30LX-EW over real TCP → the daemon → real UDP on loopback →
// decoded datagrams, checked against the simulator's ground truth.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <map>

#include "daemon_rig.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/output/udp_sender.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

constexpr std::int64_t kScanPeriodNs = 25'000'000;
constexpr auto kScene = sim::ScenarioKind::gym_static;
constexpr std::uint64_t kSeed = 11;
// Every scan is processed at 40 Hz, but not under ThreadSanitizer, whose 5-15x slowdown on two
// cores leaves the pipeline at about 30 Hz; there the daemon may only not claim more cycles than
// scans. (How fast the pipeline is, is measured by `ugvwatch bench`: docs/benchmarks.md.)
#if defined(__SANITIZE_THREAD__)
constexpr bool kFullSpeedBuild = false;
#else
constexpr bool kFullSpeedBuild = true;
#endif

}  // namespace

TEST_CASE("daemon: simulated sensor to UDP datagrams that match the ground truth", "[daemon][e2e]") {
  testing::UdpCollector alarms;
  const auto boot_ns = realtime_ns();
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(kScene, kSeed));
  sensor.start();
  // Scan by scan against the detector alone: without the hysteresis over scans, which
  // tests/pipeline/test_human_hysteresis.cpp and test_daemon_real_scans.cpp hold to its rule.
  const auto config = testing::daemon_config(sensor.port(), alarms.port(),
                                             {"alarm.send_empty=true", "laser_model.keep_threshold=1.0"});
  testing::DaemonThread daemon({}, config);
  daemon.start();
  const auto messages = alarms.collect(4s);
  CHECK(daemon.stop() == 0);

  sim::SceneSimulator truth(kScene, kSeed);
  // The same model run offline on the very scans the simulator sent: what the daemon must report.
  laser::LaserDetector offline(laser::load_model(testing::simulator_laser_model()));
  std::size_t detections = 0, heartbeats = 0, visible = 0, found = 0, humans = 0, matched = 0, identical = 0;
  std::uint64_t last_seq = 0;
  bool first = true;
  for (const auto& m : messages) {
    const auto seq = std::visit([](const auto& x) { return x.seq; }, m);
    if (!first) CHECK(seq == last_seq + 1);  // one sender, loopback: no loss, no reordering
    first = false;
    last_seq = seq;
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) {
      ++heartbeats;
      CHECK(hb->node == "ugv1");
      CHECK(hb->camera == SensorState::off);
      if (hb->laser == SensorState::ok && hb->cycles_hz > 0) {
        CHECK(hb->scans_hz == Approx(40.0).margin(4.0));
        if constexpr (kFullSpeedBuild) {
          CHECK(hb->cycles_hz == Approx(40.0).margin(4.0));
        } else {
          CHECK(hb->cycles_hz <= hb->scans_hz + 4.0);
        }
      }
      continue;
    }
    const auto& d = std::get<output::DetectionMessage>(m);
    ++detections;
    CHECK(d.fusion == "mean");
    // The scan this datagram came from, and the people the simulator put there.
    const auto index = std::llround(static_cast<double>(d.stamp_ns - boot_ns) / kScanPeriodNs);
    REQUIRE(index >= 0);
    const auto scene = truth.scan_at(index * kScanPeriodNs);
    const auto near_person = [&](double x, double y) {
      for (const auto& p : scene.people) {
        if (std::hypot(p.position_laser.x - x, p.position_laser.y - y) < 0.6) return true;
      }
      return false;
    };
    std::vector<laser::LaserDetection> expected;
    for (const auto& e : offline.detect(scene.scan)) {
      // Without a camera, a cluster is a human at the laser's own operating point.
      if (e.probability >= config.laser_model.threshold) expected.push_back(e);
    }
    // The datagram may list humans in another order (nearest first): compare as sets.
    bool same = expected.size() == d.humans.size();
    for (const auto& e : expected) {
      same = same && std::any_of(d.humans.begin(), d.humans.end(), [&](const output::HumanReport& h) {
               return std::abs(e.cluster.centroid.x - h.x) < 0.01 && std::abs(e.cluster.centroid.y - h.y) < 0.01 &&
                      std::abs(e.probability - h.p_laser) < 0.01;
             });
    }
    if (same) ++identical;
    for (const auto& h : d.humans) {
      ++humans;
      if (near_person(h.x, h.y)) ++matched;
      CHECK(h.range == Approx(std::hypot(h.x, h.y)).margin(0.02));
      CHECK_FALSE(h.p_camera.has_value());
      CHECK(h.p == Approx(h.p_laser).margin(0.01));
    }
    for (const auto& p : scene.people) {
      if (p.beam_count < 3) continue;  // fewer returns than the smallest cluster
      ++visible;
      for (const auto& h : d.humans) {
        if (std::hypot(p.position_laser.x - h.x, p.position_laser.y - h.y) < 0.6) {
          ++found;
          break;
        }
      }
    }
  }
  INFO(detections << " detection datagrams (" << identical << " identical to the offline detector), "
                  << heartbeats << " heartbeats; people visible " << visible << " times, found " << found << "; "
                  << humans << " humans reported, " << matched << " near a person");
  CHECK(heartbeats >= 3);
  CHECK(detections >= 140);  // 4 s at 40 Hz, less the connection time
  CHECK(identical == detections);  // every datagram carries exactly what the detector found
  REQUIRE(visible > 100);
  REQUIRE(humans > 0);
  CHECK(static_cast<double>(matched) / static_cast<double>(humans) > 0.8);
}

TEST_CASE("daemon: heartbeat tells the truth when the laser is unreachable", "[daemon][e2e]") {
  testing::UdpCollector alarms;
  std::uint16_t closed_port = 0;
  {
    sim::SimulatedSensor probe({}, std::make_unique<sim::SceneScanSource>(kScene, kSeed));
    probe.start();
    closed_port = probe.port();
  }
  testing::DaemonThread daemon({}, testing::daemon_config(closed_port, alarms.port()));
  daemon.start();
  const auto messages = alarms.collect(2500ms);
  CHECK(daemon.stop() == 0);
  std::size_t heartbeats = 0;
  for (const auto& m : messages) {
    const auto* hb = std::get_if<output::HeartbeatMessage>(&m);
    REQUIRE(hb != nullptr);  // nothing but heartbeats without a sensor
    ++heartbeats;
    CHECK(hb->laser == SensorState::down);
    CHECK(hb->cycles_hz == 0.0);
  }
  CHECK(heartbeats >= 2);
}

TEST_CASE("daemon: with tracking on, a person keeps one id over the scans and carries a velocity", "[daemon][e2e][tracking]") {
  testing::UdpCollector alarms;
  const auto boot_ns = realtime_ns();
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(kScene, kSeed));
  sensor.start();
  testing::DaemonThread daemon({}, testing::daemon_config(sensor.port(), alarms.port(), {"tracking.enabled=true"}));
  daemon.start();
  const auto messages = alarms.collect(4s);
  CHECK(daemon.stop() == 0);

  sim::SceneSimulator truth(kScene, kSeed);
  // For each simulated person: the track ids reported at their position, and how often.
  std::map<int, std::map<std::uint64_t, std::size_t>> ids_of_person;
  std::size_t detections = 0, tracked = 0, untracked = 0, speed_checked = 0;
  for (const auto& m : messages) {
    const auto* d = std::get_if<output::DetectionMessage>(&m);
    if (d == nullptr) continue;
    ++detections;
    const auto index = std::llround(static_cast<double>(d->stamp_ns - boot_ns) / kScanPeriodNs);
    const auto scene = truth.scan_at(index * kScanPeriodNs);
    for (const auto& h : d->humans) {
      // Velocities come exactly with track ids (a human not yet confirmed has neither).
      CHECK(h.vx.has_value() == h.vy.has_value());
      if (!h.vx) {
        ++untracked;
        continue;
      }
      ++tracked;
      CHECK(h.id >= 1);
      for (const auto& p : scene.people) {
        if (std::hypot(p.position_laser.x - h.x, p.position_laser.y - h.y) > 0.4) continue;
        ++ids_of_person[p.id][h.id];
        // The robot stands still here, so velocities relative to it are over ground: once a track
        // has settled, the velocity of a person who has walked straight for the last second (a
        // constant-velocity model lags at turns) is close to the simulated one.
        if (!p.walking || ids_of_person[p.id][h.id] <= 40 || index < 40) continue;
        const auto earlier = truth.scan_at((index - 40) * kScanPeriodNs);
        const auto same = std::find_if(earlier.people.begin(), earlier.people.end(),
                                       [&](const auto& q) { return q.id == p.id; });
        if (same == earlier.people.end() ||
            std::hypot(same->velocity_laser.x - p.velocity_laser.x, same->velocity_laser.y - p.velocity_laser.y) > 0.1)
          continue;
        ++speed_checked;
        CHECK(std::hypot(*h.vx - p.velocity_laser.x, *h.vy - p.velocity_laser.y) < 0.5);
      }
    }
  }
  INFO("tracked " << tracked << ", untracked " << untracked << " in " << detections << " detection datagrams");
  // A person in view most of the 4 s (about 110 datagrams; a few fewer under TSan, which cannot
  // keep 40 Hz), confirmed within a few scans and tracked in the rest.
  REQUIRE(detections > 60);
  REQUIRE(tracked * 10 > detections * 8);
  CHECK(untracked < tracked / 4);  // only the first scans of each track, and spurious clusters
  REQUIRE_FALSE(ids_of_person.empty());
  for (const auto& [person, ids] : ids_of_person) {
    // One id carries almost every report of a person over the 4 s.
    std::size_t total = 0, best = 0;
    for (const auto& [id, n] : ids) {
      total += n;
      best = std::max(best, n);
    }
    INFO("person " << person << ": " << ids.size() << " ids over " << total << " reports");
    CHECK(best * 10 >= total * 9);
  }
  CHECK(speed_checked > 10);
}

TEST_CASE("daemon: odometry makes track velocities over ground, anything else sent to its port is ignored",
          "[daemon][e2e][tracking][fault]") {
  testing::UdpCollector alarms;
  std::uint16_t odometry_port = 0;
  {
    testing::UdpCollector probe;  // a free loopback port, released for the daemon to bind
    odometry_port = probe.port();
  }
  const auto boot_ns = realtime_ns();
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(kScene, kSeed));
  sensor.start();
  testing::DaemonThread daemon(
      {}, testing::daemon_config(sensor.port(), alarms.port(),
                                 {"tracking.enabled=true",
                                  "tracking.odometry=\"127.0.0.1:" + std::to_string(odometry_port) + "\""}));
  daemon.start();
  // The robot claims to drive forward at 1 m/s (it stands still in the scene): people then move
  // 1 m/s faster forward over ground than relative to it. Garbage between the samples is ignored.
  std::atomic<bool> sending{true};
  std::thread odometry([&] {
    output::UdpSenderOptions o;
    o.destinations.push_back(
        config::UdpDestination{{"127.0.0.1", odometry_port, config::HostKind::ipv4}, config::Delivery::unicast});
    auto sender = output::UdpSender::open(o);
    if (!sender) return;
    const std::vector<std::string> junk = {"{\"type\":\"odometry\",\"v\":1e9,\"w\":0}", "not json",
                                           "{\"type\":\"heartbeat\"}", "{\"type\":\"odometry\",\"v\":\"fast\",\"w\":0}"};
    for (std::size_t k = 0; sending; ++k) {
      sender.value()->send(R"({"type":"odometry","v":1.0,"w":0.0})");
      sender.value()->send(junk[k % junk.size()]);
      std::this_thread::sleep_for(20ms);
    }
  });
  const auto messages = alarms.collect(5s);
  sending = false;
  odometry.join();
  CHECK(daemon.stop() == 0);

  sim::SceneSimulator truth(kScene, kSeed);
  std::map<std::uint64_t, std::size_t> reports_of_track;
  double sum_dvx = 0, sum_dvy = 0;
  std::size_t n = 0;
  for (const auto& m : messages) {
    const auto* d = std::get_if<output::DetectionMessage>(&m);
    if (d == nullptr) continue;
    const auto index = std::llround(static_cast<double>(d->stamp_ns - boot_ns) / kScanPeriodNs);
    if (index < 0) continue;
    const auto scene = truth.scan_at(index * kScanPeriodNs);
    for (const auto& h : d->humans) {
      if (!h.vx || ++reports_of_track[h.id] <= 40) continue;  // settled tracks only
      for (const auto& p : scene.people) {
        if (std::hypot(p.position_laser.x - h.x, p.position_laser.y - h.y) > 0.4) continue;
        sum_dvx += *h.vx - p.velocity_laser.x;
        sum_dvy += *h.vy - p.velocity_laser.y;
        ++n;
      }
    }
  }
  INFO("settled reports matched to a person: " << n);
  REQUIRE(n > 50);
  // On average the velocity is the person's own plus the claimed forward speed of the robot.
  CHECK(sum_dvx / static_cast<double>(n) == Approx(1.0).margin(0.25));
  CHECK(sum_dvy / static_cast<double>(n) == Approx(0.0).margin(0.25));
}
