// Whole-daemon figures: scan→datagram latency live at 40 Hz from the simulated sensor, replay
// throughput with fusion, and resident memory over a long replay.
#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core/utility.hpp>
#include <thread>

#include "live_camera.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/daemon/daemon.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_scan_source.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

namespace {

using namespace ugvwatch;
namespace fs = std::filesystem;

double rss_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0;
}

std::string model_path() {
  if (const char* p = std::getenv("UGVWATCH_LASER_MODEL")) return p;
  return std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model.txt";
}

config::Config bench_config(std::uint16_t laser_port) {
  // Alarms to a closed loopback port: sending costs what it costs, nobody needs to listen.
  const std::vector<std::string> sets = {
      "laser.address=\"tcp://127.0.0.1:" + std::to_string(laser_port) + "\"",
      "camera.backend=\"none\"",
      "alarm.destinations=[\"127.0.0.1:9\"]",
      "alarm.send_empty=true",
      "laser_model.path=\"" + model_path() + "\"",
      "node.log_level=\"warning\"",
  };
  auto c = config::config_from_overrides(sets);
  if (!c) throw std::runtime_error(c.error_text());
  return std::move(c).value();
}

// A recording of the gym_moving scene, written once per process; with `camera_fps` > 0 it also
// holds the frames of a camera watching the same scene.
const fs::path& recording(double seconds, double camera_fps = 0) {
  static std::map<std::pair<double, double>, fs::path> made;
  auto& dir = made[{seconds, camera_fps}];
  if (dir.empty()) {
    dir = fs::temp_directory_path() / ("ugvwatch-bench-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(static_cast<int>(seconds)) + "-" +
                                       std::to_string(static_cast<int>(camera_fps)));
    fs::remove_all(dir);
    sim::SynthesisOptions o;
    o.scene = sim::ScenarioKind::gym_moving;
    o.seconds = seconds;
    if (camera_fps > 0) {
      const auto config = bench_config(1);
      auto renderer = std::make_shared<sim::SceneFrameRenderer>(config.calibration, config.camera.width,
                                                                config.camera.height, bench::sprites());
      auto scene = std::make_shared<sim::SceneSimulator>(o.scene, o.seed);
      o.camera_fps = camera_fps;
      o.render_frame = [renderer, scene](std::int64_t scene_ns, Frame& frame) {
        renderer->render(scene->scan_at(scene_ns), frame.seq, frame);
      };
    }
    auto written = sim::synthesize_recording(dir, o);
    if (!written) throw std::runtime_error(written.error().message);
  }
  return dir;
}

constexpr double kLatencyRunSeconds = 12.0;

void live_latency(benchmark::State& state, bool with_camera) {
  constexpr double kFps = 30.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto config = bench_config(1);  // the sensor's port is set once it listens
    std::shared_ptr<const std::vector<Frame>> frames;
    if (with_camera) {
      config.camera.backend = config::CameraBackend::aravis;  // replaced by the simulated camera below
      config.camera.fps = kFps;
      frames = bench::prerender_frames(config, kFps, kLatencyRunSeconds + 3);
    }
    state.ResumeTiming();
    // The sensor's scene starts at time 0 when it starts, as the frames do.
    sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_moving, 3));
    const auto scene_epoch_ns = realtime_ns();
    sensor.start();
    config.laser.address.endpoint.port = sensor.port();
    daemon::DaemonOptions options;
    options.handle_signals = false;
    if (with_camera) {
      options.camera_factory = [frames, scene_epoch_ns](camera::CameraCallbacks callbacks) {
        return bench::replaying_camera(frames, kFps, scene_epoch_ns, std::move(callbacks));
      };
    }
    daemon::Daemon d(options, config);
    std::thread runner([&] { d.run(); });
    std::this_thread::sleep_for(std::chrono::duration<double>(kLatencyRunSeconds));  // p50/p99: the last 10 s
    const auto stats = d.pipeline_stats();
    d.request_stop();
    runner.join();
    state.counters["latency_p50_ms"] = stats.latency_ms_p50;
    state.counters["latency_p99_ms"] = stats.latency_ms_p99;
    state.counters["cycles"] = static_cast<double>(stats.cycles);
    state.counters["shed"] = static_cast<double>(stats.scans_shed + stats.scans_dropped);
    state.counters["with_frame"] = static_cast<double>(stats.paired);
  }
}

void BM_LiveLatency(benchmark::State& state) {
  live_latency(state, false);
  state.SetLabel("received scan to datagram sent, 40 Hz live, camera off");
}

void BM_LiveLatencyCamera(benchmark::State& state) {
  live_latency(state, true);
  state.SetLabel("received scan to datagram sent, 40 Hz laser + 30 fps simulated camera, adaptive ROIs, mean fusion");
}

std::size_t open_fds() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

void replay_throughput(benchmark::State& state, const fs::path& dir, bool camera) {
  for (auto _ : state) {
    daemon::DaemonOptions options;
    options.handle_signals = false;
    options.replay_directory = dir.string();
    options.replay_speed = 0;
    auto config = bench_config(1);
    if (camera) {
      config.camera.backend = config::CameraBackend::aravis;  // the recorded frames take its place
      config.camera.fps = 30.0;
    }
    daemon::Daemon d(options, config);
    const auto t0 = std::chrono::steady_clock::now();
    d.run();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto stats = d.pipeline_stats();
    state.SetIterationTime(wall);
    state.counters["scans_per_s"] = static_cast<double>(d.cycles()) / wall;
    state.counters["scans"] = static_cast<double>(d.cycles());
    state.counters["with_frame"] = static_cast<double>(stats.paired);
  }
}

void BM_ReplayThroughput(benchmark::State& state) {
  replay_throughput(state, recording(60), false);
  state.SetLabel("60 s gym_moving recording, laser + fusion + datagrams, --replay-speed 0");
}

void BM_ReplayThroughputCamera(benchmark::State& state) {
  replay_throughput(state, recording(20, 30.0), true);
  state.SetLabel("20 s gym_moving recording with 30 fps camera frames: laser, vision, fusion, --replay-speed 0");
}

// As a user evaluates a recording: the shipped config/ugvwatch.toml as it is (its camera section
// makes the replay read the recorded frames), a 60 s gym_moving recording with 30 fps frames,
// `ugvwatchd --replay DIR --replay-speed 0`. Argument 0: with the shipped boosted laser model
// (`laser_model.path = "laser-model.txt"`, the replay goal's measure); 1: with the shipped default,
// the ensemble of that model and the cutout network. Both from the source tree, where an
// installed daemon finds them under /usr/share. Wall time from building the daemon to the end of
// the replay, startup included; warnings only, so that the log does not mix with the figures.
void BM_ReplayShippedConfigCamera(benchmark::State& state) {
  const auto& dir = recording(60, 30.0);
  const bool ensemble = state.range(0) == 1;
  const std::string model =
      ensemble ? std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-ensemble.txt" : model_path();
  const std::vector<std::string> sets = {"laser_model.path=\"" + model + "\""};
  auto loaded = config::load_config(fs::path(UGVWATCH_SOURCE_DIR) / "config" / "ugvwatch.toml", sets);
  if (!loaded) {
    state.SkipWithError(loaded.error_text().c_str());
    return;
  }
  const config::Config shipped = std::move(loaded).value();
  // ugvwatchd turns OpenCV's own thread pool off for its process (src/daemon/main.cpp), leaving
  // vision to pipeline.workers threads; so does this case while it runs.
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(0);
  for (auto _ : state) {
    daemon::DaemonOptions options;
    options.handle_signals = false;
    options.replay_directory = dir.string();
    options.replay_speed = 0;
    options.log_level = "warning";
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t cycles = 0;
    std::uint64_t paired = 0;
    {
      daemon::Daemon d(options, shipped);
      d.run();
      cycles = d.cycles();
      paired = d.pipeline_stats().paired;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(wall);
    state.counters["scans_per_s"] = static_cast<double>(cycles) / wall;
    state.counters["scans"] = static_cast<double>(cycles);
    state.counters["with_frame"] = static_cast<double>(paired);
  }
  cv::setNumThreads(opencv_threads);
  state.SetLabel(std::string("shipped config/ugvwatch.toml, ") +
                 (ensemble ? "the shipped ensemble" : "the shipped boosted model") +
                 ", 60 s gym_moving recording with 30 fps frames, --replay-speed 0, OpenCV's pool off as in "
                 "ugvwatchd, wall time with startup");
}

// A 60 s recording replayed pass after pass at full speed for UGVWATCH_SOAK_SECONDS (default
// 600): resident memory and open descriptors after warm-up, at the middle and at the end.
void BM_ReplaySoak(benchmark::State& state) {
  const auto& dir = recording(60);
  const double seconds = std::getenv("UGVWATCH_SOAK_SECONDS") ? std::stod(std::getenv("UGVWATCH_SOAK_SECONDS")) : 600;
  for (auto _ : state) {
    daemon::DaemonOptions options;
    options.handle_signals = false;
    options.replay_directory = dir.string();
    options.replay_speed = 0;
    options.replay_passes = 1'000'000;
    daemon::Daemon d(options, bench_config(1));
    std::thread runner([&] { d.run(); });
    double rss_warm = 0, rss_mid = 0, rss_max = 0;
    std::size_t fds_warm = 0, fds_end = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int tick = 1;; ++tick) {
      std::this_thread::sleep_for(std::chrono::seconds(1));
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double r = rss_mb();
      rss_max = std::max(rss_max, r);
      if (tick == 10) {
        rss_warm = r;
        fds_warm = open_fds();
      }
      if (rss_mid == 0 && elapsed >= seconds / 2) rss_mid = r;
      if (elapsed >= seconds) break;
    }
    const double rss_end = rss_mb();
    fds_end = open_fds();
    const auto cycles = static_cast<double>(d.pipeline_stats().cycles);
    d.request_stop();
    runner.join();
    state.SetIterationTime(seconds);
    state.counters["scans"] = cycles;
    state.counters["rss_after_10s_mb"] = rss_warm;
    state.counters["rss_mid_mb"] = rss_mid;
    state.counters["rss_end_mb"] = rss_end;
    state.counters["rss_max_mb"] = rss_max;
    state.counters["fds_after_10s"] = static_cast<double>(fds_warm);
    state.counters["fds_end"] = static_cast<double>(fds_end);
  }
  state.SetLabel("60 s recording replayed in a loop at full speed");
}

}  // namespace

BENCHMARK(BM_LiveLatency)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_LiveLatencyCamera)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_ReplayThroughput)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayThroughputCamera)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayShippedConfigCamera)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplaySoak)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
