// The fleet output's cost and delay (docs/mqtt.md), in one run on the simulated 40 Hz sensor:
// - sensor stamp → subscriber: every detection's stamp_ns against the time it reaches a UDP
//   receiver and an MQTT subscriber of a local mosquitto broker (QoS 1), p50 and p99 of each;
// - the daemon's own scan → datagram latency with MQTT off and then on (A/B, same case), which
//   says whether the broker costs the pipeline anything.
// - camera on (40 Hz laser + 30 fps simulated camera), the daemon's scan → datagram p99 with the
//   MQTT fleet output and the view's debug stream both off and both on (docs/view.md), runs
//   alternating off, on, off, on, so that a drift of the machine's load shows in both.
// Needs Debian's mosquitto (/usr/sbin/mosquitto); without it the cases say so and are skipped.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "live_camera.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/daemon/daemon.hpp"
#include "ugvwatch/mqtt/mqtt_subscriber.hpp"
#include "ugvwatch/output/datagram_parser.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"
#include "ugvwatch/sim/scene_scan_source.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

extern char** environ;

namespace {

using namespace ugvwatch;
namespace fs = std::filesystem;

constexpr const char* kBroker = "/usr/sbin/mosquitto";
constexpr double kRunSeconds = 12.0;
constexpr double kSkipSeconds = 2.0;  // start-up and the first connect are not the subject

// A mosquitto of the benchmark's own on a loopback port, killed at the end.
class Broker {
 public:
  explicit Broker(std::uint16_t port) : dir_(fs::temp_directory_path() / ("ugvwatch-bench-broker-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
    std::ofstream(dir_ / "mosquitto.conf") << "listener " << port << " 127.0.0.1\nallow_anonymous true\n"
                                           << "persistence false\nlog_dest none\nuser root\n";
    const auto conf = (dir_ / "mosquitto.conf").string();
    std::vector<std::string> argv{kBroker, "-c", conf};
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, kBroker, nullptr, nullptr, args.data(), environ) != 0) pid_ = -1;
  }
  ~Broker() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  [[nodiscard]] bool started() const { return pid_ > 0; }

 private:
  fs::path dir_;
  pid_t pid_ = -1;
};

std::uint16_t free_port() {
  output::ReceiverOptions o;
  o.bind = output::parse_bind_address("127.0.0.1:0").value();
  // A UDP port number that is free is as good a guess for TCP on a quiet loopback.
  return output::DatagramReceiver::open(o).value()->local_address().port();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

config::Config bench_config(std::uint16_t laser_port, std::uint16_t alarm_port, const std::string& mqtt_url) {
  std::vector<std::string> sets = {
      "laser.address=\"tcp://127.0.0.1:" + std::to_string(laser_port) + "\"",
      "camera.backend=\"none\"",
      "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarm_port) + "\"]",
      "alarm.send_empty=true",
      "laser_model.path=\"" + std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model.txt\"",
      "node.log_level=\"warning\"",
      "mqtt.url=\"" + mqtt_url + "\"",
  };
  auto c = config::config_from_overrides(sets);
  if (!c) throw std::runtime_error(c.error_text());
  return std::move(c).value();
}

struct RunFigures {
  double pipeline_p50 = 0;
  double pipeline_p99 = 0;
  std::vector<double> udp_ms;
  std::vector<double> mqtt_ms;
  std::uint64_t detections = 0;
};

// One live run; `broker_port` 0: MQTT off.
RunFigures run(std::uint16_t broker_port) {
  RunFigures f;
  std::mutex mutex;
  output::ReceiverOptions ro;
  ro.bind = output::parse_bind_address("127.0.0.1:0").value();
  auto receiver = output::DatagramReceiver::open(ro).value();
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_moving, 3));
  sensor.start();
  const auto start_ns = realtime_ns();
  const auto counted = [&](std::int64_t stamp_ns) {
    return stamp_ns > start_ns + static_cast<std::int64_t>(kSkipSeconds * 1e9);
  };
  std::atomic<bool> stop{false};
  std::thread udp([&] {
    while (!stop) {
      auto got = receiver->receive(std::chrono::milliseconds(50));
      if (!got || !got.value()) continue;
      const auto now = realtime_ns();
      auto parsed = output::parse_datagram(got.value()->bytes);
      if (!parsed) continue;
      if (const auto* d = std::get_if<output::DetectionMessage>(&*parsed); d && counted(d->stamp_ns)) {
        std::lock_guard lock(mutex);
        f.udp_ms.push_back(static_cast<double>(now - d->stamp_ns) / 1e6);
      }
    }
  });
  std::unique_ptr<mqtt::MqttSubscriber> subscriber;
  std::thread mqtt_thread;
  if (broker_port != 0) {
    mqtt::BrokerOptions b;
    b.host = "127.0.0.1";
    b.port = broker_port;
    subscriber = mqtt::MqttSubscriber::create(
                     b, "ugv1",
                     [&](const mqtt::ReceivedMessage& m) {
                       const auto now = realtime_ns();
                       if (!m.topic.ends_with("/detection")) return;
                       auto parsed = output::parse_datagram(m.payload);
                       if (!parsed) return;
                       if (const auto* d = std::get_if<output::DetectionMessage>(&*parsed); d && counted(d->stamp_ns)) {
                         std::lock_guard lock(mutex);
                         f.mqtt_ms.push_back(static_cast<double>(now - d->stamp_ns) / 1e6);
                       }
                     })
                     .value();
    mqtt_thread = std::thread([&] {
      while (!stop) subscriber->poll(std::chrono::milliseconds(50));
    });
  }
  const auto url = broker_port != 0 ? "mqtt://127.0.0.1:" + std::to_string(broker_port) : std::string();
  daemon::DaemonOptions options;
  options.handle_signals = false;
  daemon::Daemon d(options, bench_config(sensor.port(), receiver->local_address().port(), url));
  std::thread runner([&] { d.run(); });
  std::this_thread::sleep_for(std::chrono::duration<double>(kRunSeconds));
  const auto stats = d.pipeline_stats();
  d.request_stop();
  runner.join();
  // What is still on its way arrives, then the receivers stop.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  stop = true;
  udp.join();
  if (mqtt_thread.joinable()) mqtt_thread.join();
  f.pipeline_p50 = stats.latency_ms_p50;
  f.pipeline_p99 = stats.latency_ms_p99;
  f.detections = stats.cycles;
  return f;
}

void BM_MqttLatencyAgainstUdp(benchmark::State& state) {
  if (::access(kBroker, X_OK) != 0) {
    state.SkipWithError("mosquitto is not installed (tools/install-deps)");
    return;
  }
  for (auto _ : state) {
    const auto off = run(0);
    const auto port = free_port();
    Broker broker(port);
    if (!broker.started()) {
      state.SkipWithError("mosquitto did not start");
      return;
    }
    const auto on = run(port);
    state.counters["off_pipeline_p99_ms"] = off.pipeline_p99;
    state.counters["on_pipeline_p99_ms"] = on.pipeline_p99;
    state.counters["udp_p50_ms"] = percentile(on.udp_ms, 0.5);
    state.counters["udp_p99_ms"] = percentile(on.udp_ms, 0.99);
    state.counters["mqtt_p50_ms"] = percentile(on.mqtt_ms, 0.5);
    state.counters["mqtt_p99_ms"] = percentile(on.mqtt_ms, 0.99);
    state.counters["udp_n"] = static_cast<double>(on.udp_ms.size());
    state.counters["mqtt_n"] = static_cast<double>(on.mqtt_ms.size());
  }
  state.SetLabel("sensor stamp to receiver, 40 Hz live, camera off: UDP and MQTT QoS 1 in one run; pipeline p99 MQTT off/on");
}

}  // namespace

// One live run with the camera, `outputs` on: MQTT to the broker on `broker_port` and the debug
// stream to a receiver that reads it as `ugvwatch view` does. Returns the pipeline's p99 and what
// the stream delivered.
struct CameraRunFigures {
  double pipeline_p99 = 0;
  double pipeline_p50 = 0;
  std::uint64_t cycles = 0;
  std::uint64_t stream_cycles = 0;
  std::uint64_t stream_images = 0;
};

CameraRunFigures camera_run(bool outputs, std::uint16_t broker_port,
                            const std::shared_ptr<const std::vector<Frame>>& frames, double fps) {
  CameraRunFigures f;
  output::ReceiverOptions ro;
  ro.bind = output::parse_bind_address("127.0.0.1:0").value();
  auto stream = output::DatagramReceiver::open(ro).value();
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> stream_cycles{0};
  std::atomic<std::uint64_t> stream_images{0};
  std::thread viewer([&] {
    while (!stop) {
      auto got = stream->receive(std::chrono::milliseconds(50));
      if (!got || !got.value()) continue;
      if (got.value()->bytes.starts_with(R"({"type":"cycle")")) ++stream_cycles;
      if (got.value()->bytes.starts_with(R"({"type":"image")")) ++stream_images;
    }
  });
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_moving, 3));
  const auto scene_epoch_ns = realtime_ns();
  sensor.start();
  // Alarms to a closed loopback port: sending costs what it costs, nobody needs to listen.
  auto config =
      bench_config(sensor.port(), 9, outputs ? "mqtt://127.0.0.1:" + std::to_string(broker_port) : "");
  config.camera.backend = config::CameraBackend::aravis;  // replaced by the simulated camera below
  config.camera.fps = fps;
  if (outputs) config.view.stream = "127.0.0.1:" + std::to_string(stream->local_address().port());
  daemon::DaemonOptions options;
  options.handle_signals = false;
  options.camera_factory = [frames, scene_epoch_ns, fps](camera::CameraCallbacks callbacks) {
    return bench::replaying_camera(frames, fps, scene_epoch_ns, std::move(callbacks));
  };
  daemon::Daemon d(options, config);
  std::thread runner([&] { d.run(); });
  std::this_thread::sleep_for(std::chrono::duration<double>(kRunSeconds));
  const auto stats = d.pipeline_stats();
  d.request_stop();
  runner.join();
  stop = true;
  viewer.join();
  f.pipeline_p50 = stats.latency_ms_p50;
  f.pipeline_p99 = stats.latency_ms_p99;
  f.cycles = stats.cycles;
  f.stream_cycles = stream_cycles;
  f.stream_images = stream_images;
  return f;
}

void BM_LiveLatencyCameraOutputsAB(benchmark::State& state) {
  if (::access(kBroker, X_OK) != 0) {
    state.SkipWithError("mosquitto is not installed (tools/install-deps)");
    return;
  }
  constexpr double kFps = 30.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto frames = bench::prerender_frames(bench_config(1, 9, ""), kFps, kRunSeconds + 3);
    const auto port = free_port();
    Broker broker(port);
    state.ResumeTiming();
    if (!broker.started()) {
      state.SkipWithError("mosquitto did not start");
      return;
    }
    std::vector<CameraRunFigures> off;
    std::vector<CameraRunFigures> on;
    for (int round = 0; round < 2; ++round) {
      off.push_back(camera_run(false, port, frames, kFps));
      on.push_back(camera_run(true, port, frames, kFps));
    }
    const auto mean_p99 = [](const std::vector<CameraRunFigures>& runs) {
      double sum = 0;
      for (const auto& r : runs) sum += r.pipeline_p99;
      return sum / static_cast<double>(runs.size());
    };
    state.counters["off_p99_ms"] = mean_p99(off);
    state.counters["on_p99_ms"] = mean_p99(on);
    state.counters["on_minus_off_p99_ms"] = mean_p99(on) - mean_p99(off);
    state.counters["off_p99_runs_ms_a"] = off[0].pipeline_p99;
    state.counters["off_p99_runs_ms_b"] = off[1].pipeline_p99;
    state.counters["on_p99_runs_ms_a"] = on[0].pipeline_p99;
    state.counters["on_p99_runs_ms_b"] = on[1].pipeline_p99;
    state.counters["on_p50_ms"] = (on[0].pipeline_p50 + on[1].pipeline_p50) / 2;
    state.counters["off_p50_ms"] = (off[0].pipeline_p50 + off[1].pipeline_p50) / 2;
    state.counters["stream_cycles_per_cycle"] =
        static_cast<double>(on[0].stream_cycles + on[1].stream_cycles) /
        static_cast<double>(on[0].cycles + on[1].cycles);
    state.counters["stream_images_per_s"] =
        static_cast<double>(on[0].stream_images + on[1].stream_images) / (2 * kRunSeconds);
  }
  state.SetLabel(
      "scan to datagram, 40 Hz laser + 30 fps simulated camera: MQTT and view.stream off, on, off, on");
}

BENCHMARK(BM_MqttLatencyAgainstUdp)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_LiveLatencyCameraOutputsAB)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
