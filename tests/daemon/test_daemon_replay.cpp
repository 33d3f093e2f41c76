// Replay: a live run recorded by the daemon itself, replayed twice as fast as possible, gives
// byte-identical datagrams (but for sent_ns) and the same detections as the live run.
#include <catch2/catch.hpp>
#include <map>

#include "daemon_rig.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string without_sent_ns(std::string datagram) {
  const std::string key = R"("sent_ns":)";
  const auto at = datagram.find(key);
  if (at == std::string::npos) return datagram;
  const auto digits = at + key.size();
  const auto end = datagram.find_first_not_of("0123456789", digits);
  datagram.replace(digits, end - digits, "0");
  return datagram;
}

std::vector<output::DetectionMessage> detections_of(const std::vector<output::AlarmMessage>& messages) {
  std::vector<output::DetectionMessage> out;
  for (const auto& m : messages) {
    if (const auto* d = std::get_if<output::DetectionMessage>(&m)) out.push_back(*d);
  }
  return out;
}

std::vector<std::string> replay_run(const fs::path& recording, std::vector<output::AlarmMessage>* parsed = nullptr) {
  testing::UdpCollector alarms;
  daemon::DaemonOptions options;
  options.replay_directory = recording.string();
  options.replay_speed = 0;
  testing::DaemonThread daemon(options, testing::daemon_config(1, alarms.port()));
  daemon.start();
  std::vector<std::string> raw;
  std::vector<output::AlarmMessage> messages;
  // The daemon ends by itself once the recording is processed.
  for (int i = 0; i < 100 && messages.size() < 5; ++i) {
    auto got = alarms.collect(100ms, &raw);
    messages.insert(messages.end(), got.begin(), got.end());
  }
  auto rest = alarms.collect(1500ms, &raw);
  messages.insert(messages.end(), rest.begin(), rest.end());
  CHECK(daemon.join() == 0);
  if (parsed) *parsed = messages;
  return raw;
}

}  // namespace

TEST_CASE("daemon: replays are deterministic and match the live run", "[daemon][replay]") {
  const testing::TempDir tmp;
  const auto dir = tmp / "recording";

  std::vector<output::AlarmMessage> live;
  {
    testing::UdpCollector alarms;
    sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 5));
    sensor.start();
    testing::DaemonThread daemon(
        {}, testing::daemon_config(sensor.port(), alarms.port(), {"record.directory=\"" + dir.string() + "\""}));
    daemon.start();
    live = alarms.collect(3s);
    CHECK(daemon.stop() == 0);
  }

  std::vector<output::AlarmMessage> first_parsed;
  const auto first = replay_run(dir, &first_parsed);
  const auto second = replay_run(dir);
  REQUIRE(first.size() == second.size());
  REQUIRE(first.size() > 50);
  for (std::size_t i = 0; i < first.size(); ++i) {
    INFO("datagram " << i);
    CHECK(without_sent_ns(first[i]) == without_sent_ns(second[i]));
  }

  // Every live detection is in the replay, unchanged. Matched by scan stamp: under load the live
  // pipeline may shed a scan that the replay (which never sheds) processes.
  const auto live_detections = detections_of(live);
  const auto replay_detections = detections_of(first_parsed);
  REQUIRE(live_detections.size() > 20);
  std::map<std::int64_t, output::DetectionMessage> by_stamp;
  for (const auto& d : replay_detections) by_stamp.emplace(d.stamp_ns, d);
  for (auto a : live_detections) {
    INFO("live detection at " << a.stamp_ns);
    const auto it = by_stamp.find(a.stamp_ns);
    REQUIRE(it != by_stamp.end());
    auto b = it->second;
    a.seq = b.seq = 0;  // heartbeats interleave differently live and on replay
    a.sent_ns = b.sent_ns = 0;
    CHECK(a == b);
  }
}

TEST_CASE("daemon: a recording replayed pass after pass repeats every pass, camera frames included",
          "[daemon][replay][camera]") {
  const testing::TempDir tmp;
  const auto dir = tmp / "recording";
  sim::SynthesisOptions synthesis;
  synthesis.scene = sim::ScenarioKind::gym_static;
  synthesis.seconds = 3;
  synthesis.camera_fps = 30;
  synthesis.render_frame = testing::textured_frame;
  REQUIRE(sim::synthesize_recording(dir, synthesis));

  testing::UdpCollector alarms;
  daemon::DaemonOptions options;
  options.replay_directory = dir.string();
  options.replay_speed = 0;
  options.replay_passes = 2;
  testing::DaemonThread daemon(options, testing::daemon_config(1, alarms.port(),
                                                               {"camera.backend=\"aravis\"", "camera.fps=30.0",
                                                                "alarm.send_empty=true", "fusion.rule=\"max\""}));
  daemon.start();
  const auto messages = alarms.collect(6s);
  const auto detections = detections_of(messages);
  CHECK(daemon.join() == 0);

  // One datagram per scan and pass; the second pass is the first again, a fixed time later, with
  // the same humans and the same camera probabilities.
  REQUIRE(detections.size() == 2 * 120);
  const auto shift = detections[120].stamp_ns - detections[0].stamp_ns;
  CHECK(shift > 3'000'000'000);
  std::size_t with_camera = 0;
  for (std::size_t i = 0; i < 120; ++i) {
    const auto& a = detections[i];
    const auto& b = detections[120 + i];
    CHECK(b.stamp_ns - a.stamp_ns == shift);
    REQUIRE(a.humans.size() == b.humans.size());
    for (std::size_t k = 0; k < a.humans.size(); ++k) {
      CHECK(a.humans[k].x == b.humans[k].x);
      CHECK(a.humans[k].p_laser == b.humans[k].p_laser);
      CHECK(a.humans[k].p_camera == b.humans[k].p_camera);
      if (b.humans[k].p_camera) ++with_camera;
    }
  }
  INFO("humans seen by the camera in either pass: " << with_camera);
  // The second pass had frames too: its replay heartbeats count cycles paired with a frame.
  std::size_t detections_seen = 0, paired_heartbeats_second_pass = 0;
  for (const auto& m : messages) {
    if (std::holds_alternative<output::DetectionMessage>(m)) ++detections_seen;
    const auto* hb = std::get_if<output::HeartbeatMessage>(&m);
    if (hb != nullptr && detections_seen > 120 && hb->frames_hz > 20.0) ++paired_heartbeats_second_pass;
  }
  CHECK(paired_heartbeats_second_pass >= 2);
}
