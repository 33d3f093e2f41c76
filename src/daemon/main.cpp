// ugvwatchd: exit codes 0 (clean stop), 1 (runtime failure), 2 (bad arguments or configuration).
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <opencv2/core/utility.hpp>

#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/config/to_toml.hpp"
#include "ugvwatch/daemon/daemon.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ugvwatchd: laser and camera human detection, alarms over UDP/JSON", "ugvwatchd"};
  ugvwatch::daemon::DaemonOptions options;
  bool check_only = false;
  bool print_config = false;
  std::string log_level;
  app.add_option("--config", options.config_file, "configuration file (TOML)");
  app.add_option("--set", options.overrides, "override a setting: section.key=value (TOML value), repeatable");
  app.add_flag("--check-config", check_only, "validate the configuration and exit (0 valid, 2 invalid)");
  app.add_flag("--print-config", print_config, "print the effective configuration as TOML and exit");
  app.add_option("--replay", options.replay_directory, "run on a recording instead of the live sensors");
  app.add_option("--replay-speed", options.replay_speed, "1 = recorded speed, 0 = as fast as possible")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--replay-passes", options.replay_passes, "play the recording this many times in a row")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--log-level", log_level, "override node.log_level");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "ugvwatchd: " << e.what() << "\n";
    return 2;
  }

  auto loaded = options.config_file.empty() ? ugvwatch::config::config_from_overrides(options.overrides)
                                            : ugvwatch::config::load_config(options.config_file, options.overrides);
  if (!loaded) {
    for (const auto& e : loaded.errors()) std::cerr << "ugvwatchd: " << e.to_string() << "\n";
    return 2;
  }
  auto config = std::move(loaded).value();
  if (check_only) {
    std::cout << "configuration valid\n";
    return 0;
  }
  if (print_config) {
    std::cout << ugvwatch::config::to_toml(config);
    return 0;
  }
  if (!ugvwatch::configure_logging(log_level.empty() ? config.node.log_level : log_level)) {
    std::cerr << "ugvwatchd: --log-level: unknown level '" << log_level << "'\n";
    return 2;
  }

  options.log_level = log_level;

  // OpenCV's thread count belongs to the whole process, so the process decides it, here, once. The
  // vision stage already spreads a scan's clusters over pipeline.workers threads of its own;
  // OpenCV's pool inside each resize and HOG evaluation would only oversubscribe the cores the
  // laser needs (docs/reliability.md, "Threads and global state").
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(0);
  spdlog::info("OpenCV's own thread pool off (it had {} threads): vision runs on pipeline.workers = {} threads",
               opencv_threads, config.pipeline.workers);

  // Signals are taken synchronously by the main thread (sigtimedwait); every thread started from
  // here on inherits the blocked mask, so no handler ever runs on a driver or pipeline thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  // The main thread's boundary (docs/reliability.md): exit code 1 with the reason, not an abort.
  try {
    ugvwatch::daemon::Daemon daemon(options, std::move(config));
    return daemon.run();
  } catch (const std::exception& e) {
    spdlog::critical("stopped: {}", e.what());
  } catch (...) {
    spdlog::critical("stopped: unknown exception");
  }
  return 1;
}
