// ugvwatch sim: a simulated UTM-30LX-EW on TCP (SCIP 2.0), or a USB Hokuyo on a pseudo-terminal
// behind a stable link (--pty), serving a scene or a recording, and optionally a GigE Vision
// camera that shows the same scene.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "config_options.hpp"
#include "interrupt.hpp"
#include "subcommands.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/sim/recording_scan_source.hpp"
#include "ugvwatch/sim/scan_list_source.hpp"
#include "ugvwatch/sim/sensor_profile.hpp"
#include "ugvwatch/sim/fake_gige_camera.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_scan_source.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

namespace ugvwatch::cli {

namespace {

struct Options {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 10940;
  std::string pty_link;  // non-empty: serve on a pty behind this symlink instead of TCP
  bool no_intensities = false;
  std::string scene = "gym_moving";
  std::uint64_t seed = 1;
  double seconds = 0;
  std::string write_recording;
  std::string recording;
  std::string real_scans;
  std::vector<std::string> pp;  // KEY=VALUE overrides of the presented sensor's PP reply
  bool loop = false;
  bool camera = false;
  std::string camera_interface = "127.0.0.1";
  double camera_fps = 0;
  ConfigOptions config;  // the camera's calibration and image size
  sim::SensorClockModel clock;
  sim::SensorFaults faults;
};

// Sprites are cut out of OpenCV's sample video once per machine and user.
std::filesystem::path sprite_cache() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return std::filesystem::path(xdg) / "ugvwatch" / "sprites";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::filesystem::path(home) / ".cache" / "ugvwatch" / "sprites";
  return std::filesystem::temp_directory_path() / "ugvwatch-sprites";
}

std::shared_ptr<const sim::SceneFrameRenderer> make_renderer(const Options& o) {
  const auto config = o.config.load("ugvwatch sim");
  if (!config) return nullptr;
  try {
    return std::make_shared<const sim::SceneFrameRenderer>(config->calibration, config->camera.width,
                                                           config->camera.height,
                                                           sim::load_sample_sprites(sprite_cache()));
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch sim: camera: " << e.what() << "\n";
    return nullptr;
  }
}

// The UTM-30LX-EW with the PP fields of --pp replaced, e.g. ARES=1024,AMIN=128,AMAX=895,AFRT=512,SCAN=450.
std::optional<hokuyo::SensorParameters> presented_sensor(const Options& o) {
  auto sensor = sim::utm30lx_ew_parameters();
  for (const auto& item : o.pp) {
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? std::string() : item.substr(eq + 1);
    if (key == "MODL") {
      sensor.model = value;
      continue;
    }
    long number = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), number);
    if (eq == std::string::npos || value.empty() || ec != std::errc() || end != value.data() + value.size() ||
        number < 0 || number > 1'000'000) {
      std::cerr << "ugvwatch sim: --pp: '" << item << "' is not KEY=NUMBER\n";
      return std::nullopt;
    }
    const auto n = static_cast<int>(number);
    if (key == "DMIN") sensor.min_range_mm = static_cast<std::uint32_t>(n);
    else if (key == "DMAX") sensor.max_range_mm = static_cast<std::uint32_t>(n);
    else if (key == "ARES") sensor.angular_resolution = n;
    else if (key == "AMIN") sensor.first_step = n;
    else if (key == "AMAX") sensor.last_step = n;
    else if (key == "AFRT") sensor.front_step = n;
    else if (key == "SCAN") sensor.rpm = n;
    else {
      std::cerr << "ugvwatch sim: --pp: unknown field '" << key << "' (MODL, DMIN, DMAX, ARES, AMIN, AMAX, AFRT, SCAN)\n";
      return std::nullopt;
    }
  }
  try {
    sim::validate(sensor);
  } catch (const std::invalid_argument& e) {
    std::cerr << "ugvwatch sim: --pp: " << e.what() << "\n";
    return std::nullopt;
  }
  return sensor;
}

// Real scans of a JSON-lines file (docs/evaluation.md, "Real scans") and the sensor that measured
// them: its geometry from the file, its rate from the median interval of the time stamps.
struct RealScanSession {
  std::shared_ptr<sim::ScanListSource> source;
  hokuyo::SensorParameters sensor;
  std::size_t scans = 0;
};

std::optional<RealScanSession> open_real_scans(const Options& o) {
  const auto file = evaluation::read_real_scans(o.real_scans);
  for (const auto& e : file.errors) std::cerr << "ugvwatch sim: --real-scans: skipped " << e << "\n";
  if (file.scans.size() < 2) {
    std::cerr << "ugvwatch sim: --real-scans: " << o.real_scans << ": fewer than two scans\n";
    return std::nullopt;
  }
  std::vector<double> intervals;
  for (std::size_t i = 1; i < file.scans.size(); ++i) intervals.push_back(file.scans[i].t_s - file.scans[i - 1].t_s);
  std::nth_element(intervals.begin(), intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2),
                   intervals.end());
  const double interval = intervals[intervals.size() / 2];
  const auto& first = file.scans.front().scan;
  auto sensor = sim::parameters_for_scans(first.geometry, first.ranges_mm.size(), interval > 0 ? 1.0 / interval : 0.0,
                                          "real-scans");
  if (!sensor) {
    std::cerr << "ugvwatch sim: --real-scans: " << o.real_scans
              << ": no Hokuyo step geometry fits its angles (increment not 2 pi / n, or a median interval of "
              << interval << " s)\n";
    return std::nullopt;
  }
  std::vector<Scan> scans;
  scans.reserve(file.scans.size());
  for (const auto& s : file.scans) {
    if (s.scan.ranges_mm.size() != first.ranges_mm.size()) {
      std::cerr << "ugvwatch sim: --real-scans: " << o.real_scans << ":" << s.line << ": " << s.scan.ranges_mm.size()
                << " ranges where the first scan has " << first.ranges_mm.size() << "\n";
      return std::nullopt;
    }
    scans.push_back(s.scan);
  }
  RealScanSession session;
  session.scans = scans.size();
  session.source = std::make_shared<sim::ScanListSource>(std::move(scans), sensor->first_step, o.loop);
  session.sensor = *sensor;
  return session;
}

int run(const Options& o) {
  const auto kind = sim::scenario_from_string(o.scene);
  if (!kind) {
    std::cerr << "ugvwatch sim: --scene: unknown scene '" << o.scene
              << "' (walls_and_cylinders, gym_static, gym_moving, outdoor_moving)\n";
    return 2;
  }
  if (o.camera && (!o.recording.empty() || !o.write_recording.empty())) {
    std::cerr << "ugvwatch sim: --camera shows a simulated scene: it cannot go with --recording or "
                 "--write-recording (use --camera-fps to record frames)\n";
    return 2;
  }
  if (!o.real_scans.empty() && (!o.recording.empty() || o.camera || o.camera_fps > 0 || !o.pp.empty())) {
    std::cerr << "ugvwatch sim: --real-scans serves the file's own scans and sensor geometry: it cannot go "
                 "with --recording, --camera, --camera-fps or --pp\n";
    return 2;
  }
  auto sensor = presented_sensor(o);
  if (!sensor) return 2;
  std::optional<RealScanSession> real;
  if (!o.real_scans.empty()) {
    real = open_real_scans(o);
    if (!real) return 1;
    sensor = real->sensor;
  }
  if (!o.write_recording.empty()) {
    // No sensor at all: the session a live driver would have recorded, written at full speed.
    sim::SynthesisOptions synthesis;
    synthesis.scene = *kind;
    synthesis.seed = o.seed;
    synthesis.start_ns = realtime_ns();
    synthesis.sensor = *sensor;
    if (real) {
      synthesis.source = real->source;
      synthesis.source_description = "real scans " + std::filesystem::path(o.real_scans).filename().string();
      // The whole file unless --seconds asks for less.
      synthesis.seconds = o.seconds > 0 ? o.seconds
                                        : static_cast<double>(real->scans + 1) *
                                              static_cast<double>(sim::scan_period_ns(*sensor)) / 1e9;
    } else {
      synthesis.seconds = o.seconds > 0 ? o.seconds : 60.0;
    }
    std::shared_ptr<const sim::SceneFrameRenderer> renderer;
    std::shared_ptr<sim::SceneSimulator> camera_scene;
    if (o.camera_fps > 0) {
      renderer = make_renderer(o);
      if (!renderer) return 1;
      camera_scene = std::make_shared<sim::SceneSimulator>(*kind, o.seed);
      synthesis.camera_fps = o.camera_fps;
      synthesis.render_frame = [renderer, camera_scene](std::int64_t scene_ns, Frame& frame) {
        renderer->render(camera_scene->scan_at(scene_ns), frame.seq, frame);
      };
    }
    const auto written = sim::synthesize_recording(o.write_recording, synthesis);
    if (!written) {
      std::cerr << "ugvwatch sim: --write-recording: " << written.error().message << "\n";
      return 1;
    }
    std::cout << "sim: wrote " << written.value().scans << " scans";
    if (written.value().frames > 0) std::cout << " and " << written.value().frames << " camera frames";
    std::cout << (real ? " of " + o.real_scans : " of scene " + o.scene) << " to " << o.write_recording << std::endl;
    return 0;
  }
  sim::SimulatedSensorOptions options;
  options.bind_address = o.bind;
  options.port = o.port;
  options.pty_link = o.pty_link;
  options.has_intensities = !o.no_intensities;
  options.clock = o.clock;
  options.faults = o.faults;
  options.seed = o.seed;
  options.sensor = *sensor;
  std::unique_ptr<sim::ScanSource> source;
  if (real) {
    source = std::make_unique<sim::ScanListSource>(*real->source);
  } else if (o.recording.empty()) {
    source = std::make_unique<sim::SceneScanSource>(*kind, o.seed, *sensor);
  } else {
    auto opened = sim::RecordingScanSource::open(o.recording, o.loop);
    if (!opened) {
      std::cerr << "ugvwatch sim: --recording: " << opened.error().message << "\n";
      return 1;
    }
    source = std::move(opened).value();
  }
  sim::SimulatedSensor simulated(options, std::move(source));
  std::shared_ptr<const sim::SceneFrameRenderer> renderer;
  if (o.camera) {
    renderer = make_renderer(o);  // before the sensor starts: building the sprites takes seconds
    if (!renderer) return 1;
  }
  const auto epoch_ns = realtime_ns();
  try {
    simulated.start();
  } catch (const std::exception& e) {
    if (!o.pty_link.empty()) {
      std::cerr << "ugvwatch sim: --pty " << o.pty_link << ": " << e.what() << "\n";
    } else {
      std::cerr << "ugvwatch sim: cannot listen on " << o.bind << ":" << o.port << ": " << e.what() << "\n";
    }
    return 1;
  }
  std::unique_ptr<sim::FakeGigECamera> camera;
  if (o.camera) {
    try {
      camera = std::make_unique<sim::FakeGigECamera>(
          o.camera_interface, std::make_unique<sim::SceneSimulator>(*kind, o.seed), renderer, epoch_ns);
    } catch (const std::exception& e) {
      std::cerr << "ugvwatch sim: --camera: " << e.what() << "\n";
      return 1;
    }
    std::cout << "sim: GigE Vision camera " << camera->serial_number() << " on " << o.camera_interface
              << " showing the same scene" << std::endl;
  }
  install_interrupt_handlers();
  // Scripts read the port (which may have been chosen by the system), or the link, from this line.
  const auto where = o.pty_link.empty() ? "tcp://" + o.bind + ":" + std::to_string(simulated.port())
                                        : "serial://" + o.pty_link + " (" + simulated.pty_name() + ")";
  std::cout << "sim: " << options.sensor.model << " on " << where
            << (real                   ? " real scans " + o.real_scans
                : o.recording.empty() ? " scene " + o.scene + " seed " + std::to_string(o.seed)
                                      : " recording " + o.recording)
            << " (steps " << options.sensor.first_step << ".." << options.sensor.last_step << " of "
            << options.sensor.angular_resolution << ", " << 60.0 / options.sensor.rpm * 1000.0 << " ms a scan)"
            << std::endl;
  const auto start = std::chrono::steady_clock::now();
  while (!interrupted()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (o.seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o.seconds)) break;
  }
  simulated.stop();
  if (camera) {
    std::cout << "sim: camera rendered " << camera->frames_rendered() << " frames" << std::endl;
    camera.reset();
  }
  const auto c = simulated.counters();
  std::cout << "sim: " << c.scans_sent << " scans sent, " << c.connections << " connections, " << c.corrupted_scans
            << " corrupted on purpose, " << c.reboots << " reboots" << std::endl;
  return 0;
}

}  // namespace

Runner add_sim(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "sim", "Simulated UTM-30LX-EW on TCP (SCIP 2.0), or a USB Hokuyo on a pty, serving a simulated scene");
  sub->add_option("--bind", o->bind, "address to listen on")->capture_default_str();
  sub->add_option("--port", o->port, "TCP port (0: any free port, printed on start)")->capture_default_str();
  sub->add_option("--pty", o->pty_link,
                  "serve on a pseudo-terminal behind this symlink instead of TCP (a USB scanner's stable "
                  "name); unplugging faults close the pty and re-point the link to a new one");
  sub->add_option("--replug-ms", o->faults.replug_ms,
                  "with --pty: an unplugged device is back after this many ms, on a new pty")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  sub->add_option("--scene", o->scene, "walls_and_cylinders, gym_static, gym_moving or outdoor_moving")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "scene seed")->capture_default_str();
  sub->add_option("--seconds", o->seconds, "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--recording", o->recording, "serve the scans of this recording instead of a scene")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--real-scans", o->real_scans,
                  "serve (or with --write-recording, record) the scans of a JSON-lines file of real scans "
                  "(.jsonl or .jsonl.gz), as the sensor that measured them: PP and rate from the file")
      ->check(CLI::ExistingFile);
  sub->add_option("--pp", o->pp,
                  "present another Hokuyo: PP fields replaced, comma-separated KEY=VALUE of MODL, DMIN, DMAX, "
                  "ARES, AMIN, AMAX, AFRT, SCAN (e.g. ARES=1024,AMIN=128,AMAX=895,AFRT=512,SCAN=450)")
      ->delimiter(',');
  sub->add_flag("--loop", o->loop, "with --recording or --real-scans: start again at its end");
  sub->add_option("--write-recording", o->write_recording,
                  "write a recording of --seconds (default 60) of the scene instead of serving it")
      ->check(CLI::NonexistentPath);
  sub->add_option("--clock-start-ms", o->clock.initial_ms, "device clock at boot (2^24 wrap testing)")
      ->check(CLI::Range(0u, (1u << 24) - 1));
  sub->add_option("--clock-drift-ppm", o->clock.drift_ppm, "device clock drift")->check(CLI::Range(-1000.0, 1000.0));
  sub->add_option("--bad-checksum-every", o->faults.bad_checksum_every, "corrupt every Nth scan's checksum");
  sub->add_option("--garbage-every", o->faults.garbage_every, "send garbage bytes before every Nth scan");
  sub->add_option("--truncate-every", o->faults.truncate_every, "cut every Nth scan reply short");
  sub->add_flag("--split-writes", o->faults.split_writes, "send replies in small pieces");
  sub->add_option("--disconnect-after", o->faults.disconnect_after,
                  "drop the client after N scans (with --pty: unplug, back after --replug-ms on a new pty)");
  sub->add_option("--stall-after", o->faults.stall_after, "stop sending after N scans for --stall-ms");
  sub->add_option("--stall-ms", o->faults.stall_ms, "length of a stall")->check(CLI::NonNegativeNumber);
  sub->add_option("--reboot-after", o->faults.reboot_after, "reboot the sensor after N scans on a connection");
  sub->add_flag("--no-time-sync", o->faults.refuse_time_sync, "refuse the TM time-sync commands");
  sub->add_flag("--no-intensities", o->no_intensities,
                "a model without intensities (URG-04LX-UG01): refuse ME and GE as unknown commands");
  sub->add_flag("--camera", o->camera,
                "also serve a GigE Vision camera (Aravis' fake camera) that shows the scene; needs --scene");
  sub->add_option("--camera-interface", o->camera_interface, "address or interface of the camera")
      ->capture_default_str();
  sub->add_option("--camera-fps", o->camera_fps,
                  "with --write-recording: also record camera frames of the scene at this rate")
      ->check(CLI::Range(0.0, 200.0));
  o->config.add_to(*sub);
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
