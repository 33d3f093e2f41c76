// ugvwatch bench: runs the google-benchmark cases linked into this binary and prints their figures
// as a Markdown table, headed by the machine and the command, ready for docs/benchmarks.md.
#include <benchmark/benchmark.h>
#include <sys/utsname.h>

#include <fmt/format.h>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "subcommands.hpp"

namespace ugvwatch::cli {

namespace {

struct Options {
  std::string filter = ".";
  std::string out;
  double min_time = 0.5;
};

class MarkdownReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      if (run.error_occurred) {
        rows_.push_back(fmt::format("| {} | error: {} | | | | |", run.benchmark_name(), run.error_message));
        continue;
      }
      const double ns = run.GetAdjustedRealTime() * multiplier(run.time_unit);
      const double cpu_ns = run.GetAdjustedCPUTime() * multiplier(run.time_unit);
      std::string rate;
      if (const auto it = run.counters.find("items_per_second"); it != run.counters.end()) {
        rate = fmt::format("{:.0f}/s", static_cast<double>(it->second));
      }
      std::string extra;
      for (const auto& [name, counter] : run.counters) {
        if (name == "items_per_second" || name == "bytes_per_second") continue;
        extra += fmt::format("{}={:.4g} ", name, static_cast<double>(counter));
      }
      rows_.push_back(fmt::format("| {} | {} | {} | {} | {} | {} |", run.benchmark_name(), human_time(ns),
                                  human_time(cpu_ns), run.iterations, rate, extra + run.report_label));
      Figures figures{run.benchmark_name(), ns, cpu_ns, {}};
      for (const auto& [name, counter] : run.counters) figures.counters[name] = static_cast<double>(counter);
      figures_.push_back(std::move(figures));
    }
  }
  [[nodiscard]] const std::vector<std::string>& rows() const { return rows_; }

  // The figures the goals are stated in, from this run's rows: the full frame against the
  // adaptive ROIs of 3 and 5 clusters (docs/benchmarks.md: at most 1/30 for 5), the replay
  // with camera frames under the shipped configuration, the MQTT path against UDP, and the
  // camera-on latency with MQTT and the debug stream on and off. Empty when those cases did not run.
  [[nodiscard]] std::string goal_lines() const {
    std::string lines;
    const auto* full = find("BM_VisionFullFrameDetectMultiScale");
    for (const char* clusters : {"3", "5"}) {
      const auto* rois = find(std::string("BM_VisionAdaptiveRois/") + clusters);
      if (full == nullptr || rois == nullptr) continue;
      lines += fmt::format(
          "- vision, {} clusters: adaptive ROIs {:.2f} ms CPU ({:.2f} ms wall) against full-frame detectMultiScale "
          "{:.2f} ms CPU ({:.2f} ms wall): 1/{:.1f} of it by CPU time, 1/{:.1f} by wall time\n",
          clusters, rois->cpu_ns / 1e6, rois->wall_ns / 1e6, full->cpu_ns / 1e6, full->wall_ns / 1e6,
          full->cpu_ns / rois->cpu_ns, full->wall_ns / rois->wall_ns);
    }
    for (const auto& [arg, model] :
         {std::pair{"0", "the shipped boosted model"}, std::pair{"1", "the shipped ensemble"}}) {
      const auto* replay = find(std::string("BM_ReplayShippedConfigCamera/") + arg);
      if (replay == nullptr) continue;
      if (const auto it = replay->counters.find("scans_per_s"); it != replay->counters.end()) {
        lines += fmt::format(
            "- replay with camera frames, shipped configuration, {}: {:.0f} scans/s wall, startup included "
            "(the "
            "goal: 1200 with the boosted model)\n",
            model, it->second);
      }
    }
    if (const auto* mqtt = find("BM_MqttLatencyAgainstUdp"); mqtt != nullptr && has(*mqtt, "mqtt_p99_ms")) {
      const auto& c = mqtt->counters;
      lines += fmt::format(
          "- MQTT fleet output, camera off: sensor stamp to subscriber p50 {:.1f} / p99 {:.1f} ms over the "
          "broker (QoS 1) "
          "against p50 {:.1f} / p99 {:.1f} ms over UDP, {:.0f} and {:.0f} detections received; the daemon's "
          "own p99 "
          "{:.2f} ms with MQTT off, {:.2f} ms on\n",
          c.at("mqtt_p50_ms"), c.at("mqtt_p99_ms"), c.at("udp_p50_ms"), c.at("udp_p99_ms"), c.at("mqtt_n"),
          c.at("udp_n"), c.at("off_pipeline_p99_ms"), c.at("on_pipeline_p99_ms"));
    }
    if (const auto* ab = find("BM_LiveLatencyCameraOutputsAB"); ab != nullptr && has(*ab, "on_p99_ms")) {
      const auto& c = ab->counters;
      lines += fmt::format(
          "- camera on, MQTT and the view's debug stream both on: scan to datagram p99 {:.2f} ms against "
          "{:.2f} ms "
          "with both off ({:+.2f} ms; the goal: within 2 ms), {:.2f} debug messages per cycle, {:.1f} "
          "images/s\n",
          c.at("on_p99_ms"), c.at("off_p99_ms"), c.at("on_minus_off_p99_ms"), c.at("stream_cycles_per_cycle"),
          c.at("stream_images_per_s"));
    }
    return lines;
  }

 private:
  static bool has(const auto& figures, const std::string& counter) {
    return figures.counters.count(counter) != 0;
  }
  struct Figures {
    std::string name;
    double wall_ns = 0;
    double cpu_ns = 0;
    std::map<std::string, double> counters;
  };
  // The run named `name`, or `name` followed by google-benchmark's options ("/iterations:3",
  // "/manual_time"), but not by an argument ("/5" is another case).
  [[nodiscard]] const Figures* find(const std::string& name) const {
    for (const auto& f : figures_) {
      if (f.name == name) return &f;
      const bool options_follow = f.name.size() > name.size() + 1 && f.name.compare(0, name.size(), name) == 0 &&
                                  f.name[name.size()] == '/' &&
                                  std::isdigit(static_cast<unsigned char>(f.name[name.size() + 1])) == 0;
      if (options_follow) return &f;
    }
    return nullptr;
  }
  static double multiplier(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond: return 1.0;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1.0;
  }
  static std::string human_time(double ns) {
    if (ns < 1e3) return fmt::format("{:.1f} ns", ns);
    if (ns < 1e6) return fmt::format("{:.2f} µs", ns / 1e3);
    if (ns < 1e9) return fmt::format("{:.2f} ms", ns / 1e6);
    return fmt::format("{:.2f} s", ns / 1e9);
  }
  std::vector<std::string> rows_;
  std::vector<Figures> figures_;
};

std::string machine_line() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  utsname u{};
  uname(&u);
  return fmt::format("{}, {} hardware threads, {} {}", cpu, std::thread::hardware_concurrency(), u.sysname,
                     u.release);
}

int run(const Options& o) {
  std::vector<std::string> args = {"ugvwatch-bench", "--benchmark_filter=" + o.filter,
                                   fmt::format("--benchmark_min_time={}", o.min_time)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  MarkdownReporter reporter;
  const auto count = benchmark::RunSpecifiedBenchmarks(&reporter);
  if (count == 0) {
    std::cerr << "ugvwatch bench: no benchmark matches --filter '" << o.filter
              << "' (a build configured with -DUGVWATCH_BENCHMARKS=OFF has none)\n";
    return 2;
  }
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::string table = fmt::format("Machine: {}; load average {:.2f} {:.2f} {:.2f} at the end\nCommand: `ugvwatch bench --filter '{}' --min-time {}`\n\n",
                                  machine_line(), load[0], load[1], load[2], o.filter, o.min_time);
  // Wall time for what runs for real time (latency, replay); CPU time of the calling thread for the
  // single-threaded kernels, which is the steadier figure on a loaded machine.
  table += "| benchmark | wall per iteration | CPU per iteration | iterations | rate | notes |\n|---|---|---|---|---|---|\n";
  for (const auto& row : reporter.rows()) table += row + "\n";
  if (const auto goals = reporter.goal_lines(); !goals.empty()) table += "\nAgainst the goals:\n\n" + goals;
  std::cout << table;
  if (!o.out.empty()) {
    std::ofstream file(o.out);
    file << table;
    if (!file) {
      std::cerr << "ugvwatch bench: cannot write " << o.out << "\n";
      return 1;
    }
  }
  benchmark::Shutdown();
  return 0;
}

}  // namespace

Runner add_bench(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand("bench", "Run the benchmarks and print their figures as a Markdown table");
  sub->add_option("--filter", o->filter, "regular expression selecting benchmarks")->capture_default_str();
  sub->add_option("--out", o->out, "also write the table to this file");
  sub->add_option("--min-time", o->min_time, "minimum seconds per benchmark")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
