// ugvwatch view [--replay DIR | --stream ADDR:PORT] [--bind ADDR:PORT]: what the detector sees,
// live in a browser page (docs/view.md). With --replay, the daemon's own code runs the recording
// (as `ugvwatchd --replay` does) with a cycle observer that paces it for a person and hands every
// cycle to the page's server; no alarm datagram leaves the process. Without, it relays the debug
// stream a running daemon sends to a loopback port (its view.stream).
#include <atomic>
#include <chrono>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <thread>

#include "config_options.hpp"
#include "interrupt.hpp"
#include "subcommands.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/daemon/daemon.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"
#include "ugvwatch/view/cycle_message.hpp"
#include "ugvwatch/view/image_pacing.hpp"
#include "ugvwatch/view/replay_pacer.hpp"
#include "ugvwatch/view/stream_relay.hpp"
#include "ugvwatch/view/view_server.hpp"
#include "ugvwatch/wiring/view_options.hpp"

namespace ugvwatch::cli {

namespace {

constexpr std::int64_t kImageIntervalNs = 200'000'000;  // at most 5 camera images a second

struct Options {
  std::string replay;
  std::string stream = "127.0.0.1:5610";
  std::string bind = "127.0.0.1:8080";
  double speed = 1.0;
  bool paused = false;
  ConfigOptions config;
};

// "HOST:PORT" or "[V6]:PORT"; false when it is not that.
bool split_bind(const std::string& bind, view::ViewServerOptions& out) {
  const auto colon = bind.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == bind.size()) return false;
  std::string host = bind.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const auto port_text = bind.substr(colon + 1);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5) return false;
  const auto port = std::stoul(port_text);
  if (port > 65535) return false;
  out.address = host;
  out.port = static_cast<std::uint16_t>(port);
  return true;
}

// Turns each observed cycle into the page's messages, on the pipeline thread.
class CycleRelay {
 public:
  CycleRelay(view::ViewServer& server, view::ReplayPacer& pacer, view::ZoneOutline zone)
      : server_(server), pacer_(pacer), zone_(zone) {}

  void on_cycle(const daemon::ObservedCycle& observed) {
    pacer_.wait_for(observed.cycle.stamp_ns);
    const view::CycleMessageInput input{observed.cycle, observed.detection, observed.datagram_seq,
                                        observed.tracking,  zone_,           pacer_.state()};
    view::cycle_message(input, text_);
    server_.publish(view::MessageKind::cycle, text_);
    const Frame* frame = observed.cycle.frame;
    if (frame != nullptr && image_pacing_.take(frame->seq, monotonic_ns())) {
      try {
        server_.publish(view::MessageKind::image, view::image_message(*frame));
      } catch (const std::exception& e) {
        spdlog::warn("view: camera frame not shown: {}", e.what());
      }
    }
  }

 private:
  view::ViewServer& server_;
  view::ReplayPacer& pacer_;
  view::ZoneOutline zone_;
  std::string text_;
  view::ImagePacing image_pacing_{kImageIntervalNs};
};

// A running daemon: its debug stream's datagrams, checked and handed to the page as they come.
int run_live(const Options& o, const view::ViewServerOptions& server_options) {
  if (!o.config.file.empty() || !o.config.overrides.empty()) {
    // The daemon's own configuration decides what it streams; a viewer's would change nothing.
    std::cerr << "ugvwatch view: --config and --set go with --replay; a running daemon streams what its own "
                 "configuration says\n";
    return 2;
  }
  auto bind = output::parse_bind_address(o.stream);
  if (!bind) {
    std::cerr << "ugvwatch view: --stream: " << bind.error().message << "\n";
    return 2;
  }
  output::ReceiverOptions receiver_options;
  receiver_options.bind = bind.value();
  auto receiver = output::DatagramReceiver::open(receiver_options);
  if (!receiver) {
    std::cerr << "ugvwatch view: --stream " << o.stream << ": " << receiver.error().message << "\n";
    return 1;
  }
  install_interrupt_handlers();
  std::unique_ptr<view::ViewServer> server;
  try {
    server = std::make_unique<view::ViewServer>(server_options, [](std::string_view control) {
      spdlog::info("view: '{}' ignored: a running daemon is not paused or stepped", control);
    });
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch " << e.what() << "\n";
    return 1;
  }
  const auto stream_address = receiver.value()->local_address().to_string();
  std::cout << "view: " << server->url() << std::endl;
  std::cerr << "view: waiting for a daemon's debug stream on " << stream_address << " (its view.stream = \""
            << stream_address << "\")\n";

  RepeatLimiter refused_log;
  bool receiving = false;
  while (!interrupted()) {
    auto got = receiver.value()->receive(std::chrono::milliseconds(100));
    if (!got) {
      spdlog::warn("view: --stream {}: {}", stream_address, got.error().message);
      continue;
    }
    if (!got.value()) continue;
    const auto& datagram = *got.value();
    const auto kind = datagram.cut ? std::nullopt : view::stream_message_kind(datagram.bytes);
    if (!kind) {
      if (refused_log.admit(monotonic_ns())) {
        spdlog::warn("view: a datagram of {} bytes from {} is not a debug-stream message{}; not shown{}",
                     datagram.bytes.size(), datagram.source.to_string(),
                     datagram.cut ? " (cut at 64 KiB)" : "", refused_log.note());
      }
      continue;
    }
    if (!receiving) {
      receiving = true;
      std::cerr << "view: receiving the debug stream of " << datagram.source.to_string() << "\n";
    }
    server->publish(*kind, std::string(datagram.bytes));
  }
  server->stop();
  return 0;
}

int run_replay(const Options& o, const view::ViewServerOptions& server_options) {
  auto config = o.config.load("ugvwatch view");
  if (!config) return 2;
  // The view shows the detections; it does not raise alarms on the network.
  config->alarm.destinations.clear();
  config->record.directory.clear();
  config->view.stream.clear();

  install_interrupt_handlers();
  // As ugvwatchd does: the vision stage's helpers are the parallelism, not OpenCV's own pool.
  cv::setNumThreads(0);

  view::ReplayPacer pacer(o.speed, o.paused);
  std::unique_ptr<view::ViewServer> server;
  try {
    server = std::make_unique<view::ViewServer>(server_options, [&pacer](std::string_view control) {
      if (!pacer.apply(control)) spdlog::warn("view: unknown control '{}'", control);
    });
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch " << e.what() << "\n";
    return 1;
  }
  std::cout << "view: " << server->url() << std::endl;

  CycleRelay relay(*server, pacer, wiring::view_zone(*config));
  daemon::DaemonOptions daemon_options;
  daemon_options.replay_directory = o.replay;
  daemon_options.replay_speed = 0;  // the pacer holds each cycle to its time instead
  daemon_options.handle_signals = false;
  daemon_options.cycle_observer = [&relay](const daemon::ObservedCycle& c) { relay.on_cycle(c); };
  daemon::Daemon replay(daemon_options, *config);

  std::atomic<bool> replay_done{false};
  std::atomic<int> replay_rc{0};
  std::thread replay_thread([&] {
    try {
      replay_rc = replay.run();
    } catch (const std::exception& e) {
      spdlog::error("view: replay failed: {}", e.what());
      replay_rc = 1;
    }
    replay_done = true;
  });
  // The page stays up after the recording ended, showing its last cycle, until SIGINT/SIGTERM.
  bool reported_end = false;
  while (!interrupted()) {
    if (replay_done && !reported_end) {
      reported_end = true;
      if (replay_rc != 0) break;
      std::cerr << "view: end of the recording after " << replay.cycles() << " cycles; still serving\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  pacer.stop();
  replay.request_stop();
  replay_thread.join();
  server->stop();
  if (replay_rc != 0) {
    std::cerr << "ugvwatch view: the replay could not run (see the log above)\n";
    return 1;
  }
  return 0;
}

int run(const Options& o) {
  view::ViewServerOptions server_options;
  if (!split_bind(o.bind, server_options)) {
    std::cerr << "ugvwatch view: --bind: expected ADDRESS:PORT, got '" << o.bind << "'\n";
    return 2;
  }
  return o.replay.empty() ? run_live(o, server_options) : run_replay(o, server_options);
}

}  // namespace

Runner add_view(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "view",
      "Show what the detector sees in a web page: a recording replayed, or a running daemon's debug stream");
  auto* replay = sub->add_option("--replay", o->replay, "recording directory to run the pipeline over");
  sub->add_option(
         "--stream", o->stream,
         "without --replay: ADDRESS:PORT to receive a running daemon's debug stream on (its view.stream)")
      ->capture_default_str()
      ->excludes(replay);
  sub->add_option("--bind", o->bind, "ADDRESS:PORT to serve the page on (port 0: any free port, printed)")
      ->capture_default_str();
  sub->add_option("--speed", o->speed, "replay speed to start with (1 = recorded time; the page changes it)")
      ->check(CLI::Range(view::ReplayPacer::kMinSpeed, view::ReplayPacer::kMaxSpeed))
      ->capture_default_str()
      ->needs(replay);
  sub->add_flag("--paused", o->paused, "start paused (the page's step and resume go on)")->needs(replay);
  o->config.add_to(*sub);
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
