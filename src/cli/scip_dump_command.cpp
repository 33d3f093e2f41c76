// ugvwatch scip-dump: one JSON line per complete, checksum-valid scan (docs/formats.md, "scip-dump output").
#include <optional>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>

#include "interrupt.hpp"
#include "subcommands.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/common/spsc_pool_queue.hpp"
#include "ugvwatch/replay/laser_replay.hpp"

namespace ugvwatch::cli {

namespace {

struct Options {
  std::string laser;
  std::string recording;
  double speed = 0;
  std::int64_t count = 0;
  bool intensities = false;
  std::optional<int> start;  // unset: the sensor's first step (PP's AMIN)
  std::optional<int> end;    // unset: its last step (AMAX)
  double silence_limit_s = 10.0;
  int baud = 115200;
};

void print_scan(const Scan& scan, std::uint64_t seq, std::string& line) {
  line.clear();
  fmt::format_to(std::back_inserter(line), R"({{"seq":{},"device_ms":{},"host_ns":{},"start":{},"end":{},"ranges_mm":[)",
                 seq, scan.device_ms, scan.host_ns, scan.geometry.first_step,
                 scan.geometry.last_step(scan.ranges_mm.size()));
  for (std::size_t i = 0; i < scan.ranges_mm.size(); ++i) {
    if (i) line.push_back(',');
    fmt::format_to(std::back_inserter(line), "{}", scan.ranges_mm[i]);
  }
  line.push_back(']');
  if (!scan.intensities.empty()) {
    line += R"(,"intensities":[)";
    for (std::size_t i = 0; i < scan.intensities.size(); ++i) {
      if (i) line.push_back(',');
      fmt::format_to(std::back_inserter(line), "{}", scan.intensities[i]);
    }
    line.push_back(']');
  }
  line += "}\n";
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);
}

// The same output from a recording: the scans its laser part decodes to, as the live run saw them.
int run_recording(const Options& o) {
  auto replay = replay::LaserReplay::open(o.recording);
  if (!replay) {
    std::cerr << "ugvwatch scip-dump: --recording: " << replay.error().message << "\n";
    return 1;
  }
  install_interrupt_handlers();
  std::string line;
  std::uint64_t printed = 0;
  replay->run(
      o.speed, [&](const Scan& scan) { print_scan(scan, printed++, line); },
      [&] { return !interrupted() && (o.count <= 0 || printed < static_cast<std::uint64_t>(o.count)); });
  const auto& c = replay->counters();
  std::cerr << "scip-dump: " << printed << " scans printed from " << o.recording << ", " << c.dropped_scans
            << " dropped, " << c.connections << " connections recorded, " << replay->reader().issues().size()
            << " damaged parts skipped\n";
  return 0;
}

int run(const Options& o) {
  if (!o.recording.empty()) return run_recording(o);
  hokuyo::HokuyoDriverOptions options;
  if (const auto error = hokuyo::HokuyoDriver::parse_address(o.laser, options); !error.empty()) {
    std::cerr << "ugvwatch scip-dump: --laser: " << error << "\n";
    return 2;
  }
  options.baud = o.baud;
  options.request.intensities = o.intensities;
  options.steps.first = o.start;
  options.steps.last = o.end;

  // The driver thread only copies into a free slot; printing (which may block on a slow pipe)
  // happens here, so a slow reader never stalls the sensor connection.
  common::SpscPoolQueue<Scan> queue(256);
  std::atomic<std::uint64_t> overflow{0};
  hokuyo::HokuyoDriver driver(
      options,
      [&](const Scan& scan) {
        if (Scan* slot = queue.try_acquire()) {
          *slot = scan;
          queue.publish(slot);
        } else {
          ++overflow;
        }
      },
      [&](SensorState state, std::string_view reason) {
        std::cerr << "scip-dump: laser " << to_string(state) << ": " << reason << "\n";
      });

  install_interrupt_handlers();
  driver.start();

  std::uint64_t printed = 0;
  std::uint64_t reported_drops = 0;
  RepeatLimiter drops_log;
  std::string line;
  auto last_scan = monotonic_ns();
  const auto limit_ns = static_cast<std::int64_t>(o.silence_limit_s * 1e9);
  int status = 0;
  while (!interrupted() && (o.count <= 0 || printed < static_cast<std::uint64_t>(o.count))) {
    if (Scan* scan = queue.pop_for(std::chrono::milliseconds(50))) {
      print_scan(*scan, printed++, line);
      queue.release(scan);
      last_scan = monotonic_ns();
      if (std::ferror(stdout)) break;
    } else if (monotonic_ns() - last_scan > limit_ns) {
      std::cerr << "scip-dump: no scan for " << o.silence_limit_s << " s from " << o.laser << "\n";
      status = 1;
      break;
    }
    // A garbled stream drops scans at up to the scan rate: the running total is reported when it
    // first grows, then at most once per interval (docs/reliability.md, "Logs").
    const auto drops = driver.counters().dropped_scans + overflow.load();
    if (drops != reported_drops && drops_log.admit(monotonic_ns())) {
      std::cerr << "scip-dump: dropped scans: " << drops << "\n";
      reported_drops = drops;
    }
  }
  driver.stop();
  const auto c = driver.counters();
  std::cerr << "scip-dump: " << printed << " scans printed, " << c.dropped_scans + overflow.load()
            << " dropped, " << c.connections << " connections\n";
  return status;
}

}  // namespace

Runner add_scip_dump(CLI::App& app) {
  auto options = std::make_shared<Options>();
  auto* sub = app.add_subcommand("scip-dump", "Decode a live SCIP 2.0 stream: one JSON line per valid scan");
  auto* laser = sub->add_option("--laser", options->laser, "sensor address, tcp://HOST:PORT or serial:///dev/DEVICE");
  auto* recording = sub->add_option("--recording", options->recording, "decode a recording directory instead");
  laser->excludes(recording);
  sub->add_option("--speed", options->speed, "with --recording: 1 = recorded speed, 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--count", options->count, "exit 0 after N scans (0: until interrupted)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--baud", options->baud, "with serial://: the line speed (a USB scanner ignores it)")
      ->check(CLI::IsMember(std::vector<int>{9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000,
                                             921600, 1000000, 2000000}))
      ->capture_default_str();
  sub->add_flag("--intensities", options->intensities, "stream ranges and intensities (ME)");
  sub->add_option("--start", options->start, "first step (default: the sensor's first, AMIN of its PP reply)")
      ->check(CLI::Range(0, 9999));
  sub->add_option("--end", options->end, "last step (default: the sensor's last, AMAX of its PP reply)")
      ->check(CLI::Range(0, 9999));
  sub->add_option("--silence-limit", options->silence_limit_s, "exit 1 after this many seconds without a scan")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [options] {
    if (options->laser.empty() && options->recording.empty()) {
      std::cerr << "ugvwatch: scip-dump: --laser or --recording is required\n";
      return 2;
    }
    if (options->start && options->end && *options->end < *options->start) {
      std::cerr << "ugvwatch scip-dump: --end " << *options->end << " is before --start " << *options->start
                << "\n";
      return 2;
    }
    return run(*options);
  };
}

}  // namespace ugvwatch::cli
