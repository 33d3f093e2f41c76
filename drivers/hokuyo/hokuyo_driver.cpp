#include "ugvwatch/hokuyo/hokuyo_driver.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
// clang-format off: the order matters
#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <boost/asio.hpp>
// clang-format on
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <thread>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/common/result.hpp"
#include "ugvwatch/common/unique_fd.hpp"
#include "ugvwatch/hokuyo/scan_stream.hpp"
#include "ugvwatch/hokuyo/scip_handshake.hpp"

namespace ugvwatch::hokuyo {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using boost::system::error_code;

namespace {

speed_t termios_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    default: return B115200;
  }
}

// An open serial device: its descriptor and the node the path led to on this open (a by-id
// link's target).
struct OpenedDevice {
  UniqueFd fd;
  std::string resolved;
};

// Opens `path` as a raw 8N1 serial line, exclusively. Runs on the opener thread, never on the
// I/O thread: open(2) of a USB CDC-ACM node waits for control transfers to the device.
Result<OpenedDevice> open_serial_device(const std::string& path, int baud) {
  OpenedDevice device;
  // Resolved on every open, so that a stable name follows the scanner to its new ttyACM number.
  if (char* real = ::realpath(path.c_str(), nullptr)) {
    device.resolved = real;
    std::free(real);
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    const std::string named = device.resolved.empty() || device.resolved == path
                                  ? "serial device " + path
                                  : "serial device " + path + " (" + device.resolved + ")";
    switch (e) {
      case EBUSY:
        return error_message(named +
                             " is busy: another process holds it open (ModemManager, a terminal, "
                             "another driver); see docs/design.md, \"Serial transport\"");
      case EACCES:
      case EPERM:
        return error_message(named + ": permission denied (the user needs the group dialout)");
      case ENOENT:
      case ENODEV:
      case ENXIO:
        return error_message(named + " is not there (unplugged?): " + std::strerror(e));
      default:
        return error_message("cannot open " + named + ": " + std::strerror(e));
    }
  }
  device.fd = UniqueFd(fd);  // closes it on every way out below
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0)
    return error_message(path + " is not a serial device: " + std::strerror(errno));
  // Nobody else may open it while we stream: a second reader would take half of every reply.
  ::ioctl(fd, TIOCEXCL);
  // Raw: SCIP is bytes and LFs, no echo, no CR/LF translation, no flow control characters.
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, termios_speed(baud));
  ::cfsetospeed(&tio, termios_speed(baud));
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    return error_message("cannot set " + path + " to raw mode: " + std::strerror(errno));
  }
  // Whatever a previous client left in the buffers (a stream still running) is not ours.
  ::tcflush(fd, TCIOFLUSH);
  return device;
}

}  // namespace

// Everything that lives on the I/O thread. Members are touched only from handlers running on
// io_, except the atomics (read by counters()) and the start/stop entry points, which post.
class HokuyoDriver::Session {
 public:
  Session(HokuyoDriverOptions options, ScanCallback on_scan, StateCallback on_state, TransportEventSink* tap,
          std::atomic<SensorState>& state)
      : options_(std::move(options)),
        on_scan_(std::move(on_scan)),
        on_state_(std::move(on_state)),
        tap_(tap),
        state_(state),
        socket_(io_),
        serial_(io_),
        resolver_(io_),
        reply_timer_(io_),
        scan_timer_(io_),
        retry_timer_(io_),
        stream_([this](const Scan& scan) { deliver(scan); },
                [this](std::string_view message) { report_problem(message); }) {
    serial_mode_ = !options_.device.empty();
    address_ = serial_mode_ ? options_.device : options_.host + ":" + std::to_string(options_.port);
    stream_.set_reply_observer([this](const ScipResponse& reply) { advance_handshake(reply); });
  }

  void run() {
    asio::post(io_, [this] { connect(); });
    thread_ = std::thread([this] {
      // The I/O thread's boundary (docs/reliability.md): a handler that throws fails the
      // connection like a transport fault (down, reconnect with back-off) and the loop runs on.
      for (;;) {
        std::string what;
        try {
          io_.run();
          return;
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
          what = "unknown exception";
        }
        try {
          fail("driver failed: " + what);
        } catch (...) {
          spdlog::critical("laser {}: driver failed ({}) and could not recover", address_, what);
          return;
        }
      }
    });
  }

  void stop() {
    if (!thread_.joinable()) return;
    asio::post(io_, [this] { shut_down(); });
    thread_.join();
    opener_.join();
  }

  HokuyoDriverCounters counters() const {
    HokuyoDriverCounters c;
    c.scans = scans_.load();
    c.dropped_scans = dropped_scans_.load();
    c.dropped_replies = dropped_replies_.load();
    c.connections = connections_.load();
    c.connect_failures = connect_failures_.load();
    c.stalls = stalls_.load();
    c.bytes_received = bytes_received_.load();
    return c;
  }

 private:
  // A garbled stream reports a problem per reply, up to the scan rate: the first is logged at
  // once, then one line per interval with the count of the others; every one is still counted
  // (docs/reliability.md, "Logs"). The messages quote the sensor's bytes only escaped.
  void report_problem(std::string_view message) {
    if (problem_log_.admit(monotonic_ns()))
      spdlog::warn("laser {}: {}{}", address_, message, problem_log_.note());
  }

  // The owner hears of every change of state and, while not ok, of every new reason, so that what
  // it reports (the heartbeat's laser_reason) is the current one.
  void set_state(SensorState s, std::string_view reason) {
    const bool changed = state_.exchange(s) != s;
    if (!changed && (s == SensorState::ok || reason == last_reason_)) return;
    last_reason_ = reason;
    if (on_state_) on_state_(s, reason);
  }

  void connect() {
    if (stopping_) return;
    if (serial_mode_) return open_device();
    resolver_.async_resolve(options_.host, std::to_string(options_.port),
                            [this](const error_code& ec, const tcp::resolver::results_type& results) {
                              if (ec) return fail("cannot resolve " + options_.host + ": " + ec.message());
                              arm(reply_timer_, options_.connect_timeout, "connect timed out");
                              asio::async_connect(socket_, results, [this](const error_code& e, const tcp::endpoint&) {
                                reply_timer_.cancel();
                                if (e) return fail("connect to " + address_ + " failed: " + e.message());
                                on_connected();
                              });
                            });
  }

  // The open runs on the opener thread; its result comes back to the I/O thread. The work guard
  // keeps the I/O loop alive meanwhile, so that stop() waits for an open in flight and closes it.
  void open_device() {
    asio::post(opener_, [this, attempt = ++open_attempt_, work = asio::make_work_guard(io_)]() mutable {
      auto opened =
          std::make_shared<Result<OpenedDevice>>(open_serial_device(options_.device, options_.baud));
      asio::post(io_, [this, attempt, opened, work = std::move(work)] {
        if (stopping_ || attempt != open_attempt_) return;  // the descriptor closes with `opened`
        if (!*opened) return fail(opened->error_text());
        auto& device = opened->value();
        error_code ec;
        serial_.assign(device.fd.get(), ec);
        if (ec) return fail("cannot use " + options_.device + ": " + ec.message());
        (void)device.fd.release();
        if (!device.resolved.empty() && device.resolved != options_.device)
          spdlog::info("laser {}: opened {}", address_, device.resolved);
        on_connected();
      });
    });
  }

  void on_connected() {
    if (!serial_mode_) socket_.set_option(tcp::no_delay(true));
    ++connections_;
    ++generation_;
    connected_ = true;
    const auto now = realtime_ns();
    const auto described = serial_mode_ ? "serial://" + options_.device : address_;
    if (tap_) tap_->on_connected(now, described);
    stream_.on_connected(now, described);
    handshake_.emplace(options_.request, options_.steps, "u" + std::to_string(generation_ % 1000));
    spdlog::info("laser {}: {}, starting handshake", address_, serial_mode_ ? "open" : "connected");
    send(handshake_->start());
    arm(reply_timer_, options_.reply_timeout, "no reply to SCIP2.0");
    read();
  }

  // A serial device that goes away ends in EOF (the tty hung up) or in EIO/ENODEV.
  std::string read_failure(const error_code& ec) const {
    if (!serial_mode_) return ec == asio::error::eof ? "sensor closed the connection" : "read failed: " + ec.message();
    if (ec == asio::error::eof) return "serial device hung up (unplugged?)";
    return "serial device gone (unplugged?): read failed: " + ec.message();
  }

  template <typename Handler>
  void read_some(Handler&& handler) {
    if (serial_mode_) {
      serial_.async_read_some(asio::buffer(buffer_), std::forward<Handler>(handler));
    } else {
      socket_.async_read_some(asio::buffer(buffer_), std::forward<Handler>(handler));
    }
  }

  template <typename Handler>
  void write_all(const std::string& bytes, Handler&& handler) {
    if (serial_mode_) {
      asio::async_write(serial_, asio::buffer(bytes), std::forward<Handler>(handler));
    } else {
      asio::async_write(socket_, asio::buffer(bytes), std::forward<Handler>(handler));
    }
  }

  void read() {
    read_some([this, generation = generation_](const error_code& ec, std::size_t n) {
      if (generation != generation_ || !connected_) return;
      if (ec) return fail(read_failure(ec));
      const auto now = realtime_ns();
      bytes_received_ += n;
      const std::span<const char> bytes(buffer_.data(), n);
      if (tap_) tap_->on_received(now, bytes);
      stream_.on_received(now, bytes);
      sync_counters();
      if (connected_) read();
    });
  }

  void send(std::string command) {
    const auto now = realtime_ns();
    if (tap_) tap_->on_sent(now, command);
    stream_.on_sent(now, command);
    outbox_.push_back(std::move(command));
    if (outbox_.size() == 1) write_next();
  }

  void write_next() {
    if (outbox_.empty() || !connected_) return;
    write_all(outbox_.front(), [this, generation = generation_](const error_code& ec, std::size_t) {
      if (generation != generation_ || !connected_) return;
      if (ec) return fail("write failed: " + ec.message());
      outbox_.pop_front();
      write_next();
    });
  }

  void advance_handshake(const ScipResponse& reply) {
    if (!handshake_ || handshake_->streaming()) return;
    const auto step = handshake_->on_reply(reply);
    if (!step.warning.empty()) spdlog::warn("laser {}: {}", address_, step.warning);
    if (!step.failure.empty()) {
      if (step.configuration) backoff_ = options_.backoff_max;
      return fail(step.failure);
    }
    if (step.streaming) {
      reply_timer_.cancel();
      const auto& r = handshake_->request();
      spdlog::info("laser {}: streaming steps {}..{} of the {}", address_, r.start_step, r.end_step,
                   handshake_->parameters() ? escape_bytes(handshake_->parameters()->model) : std::string("sensor"));
      watch_for_scans();
      return;
    }
    if (step.send) {
      send(*step.send);
      arm(reply_timer_, options_.reply_timeout, "no reply to " + handshake_->pending_echo());
    }
  }

  void deliver(const Scan& scan) {
    ++scans_;
    last_scan_mono_ns_ = monotonic_ns();
    if (scans_since_connect_++ == 20) backoff_ = options_.backoff_min;  // a healthy stream resets back-off
    set_state(SensorState::ok, "streaming");
    if (on_scan_) on_scan_(scan);
  }

  // One timer watches the stream: "stale" after stale_after without a scan, reconnect after stall_timeout.
  void watch_for_scans() {
    last_scan_mono_ns_ = monotonic_ns();
    scan_timer_.expires_after(options_.stale_after / 2);
    scan_timer_.async_wait([this, generation = generation_](const error_code& ec) {
      if (ec || generation != generation_ || !connected_) return;
      const auto silent = std::chrono::nanoseconds(monotonic_ns() - last_scan_mono_ns_);
      if (silent >= options_.stall_timeout) {
        ++stalls_;
        return fail("no scan for " + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(silent).count()) +
                    " ms: stream stalled");
      }
      if (silent >= options_.stale_after) set_state(SensorState::stale, "no scan for more than stale_after");
      const auto saved = last_scan_mono_ns_;
      watch_for_scans();
      last_scan_mono_ns_ = saved;
    });
  }

  void arm(asio::steady_timer& timer, std::chrono::milliseconds after, std::string reason) {
    timer.expires_after(after);
    timer.async_wait([this, reason = std::move(reason), generation = generation_](const error_code& ec) {
      if (ec || generation != generation_) return;
      fail(reason);
    });
  }

  void close_connection(std::string_view reason) {
    reply_timer_.cancel();
    scan_timer_.cancel();
    error_code ignored;
    if (serial_mode_) {
      // TIOCEXCL outlives our descriptor while anyone else holds the tty: give it up first, or
      // our own next open would be refused with EBUSY.
      if (serial_.is_open()) ::ioctl(serial_.native_handle(), TIOCNXCL);
      serial_.close(ignored);
    } else {
      socket_.shutdown(tcp::socket::shutdown_both, ignored);
      socket_.close(ignored);
    }
    outbox_.clear();
    if (connected_) {
      const auto now = realtime_ns();
      if (tap_) tap_->on_disconnected(now, reason);
      stream_.on_disconnected(now, reason);
    }
    connected_ = false;
    handshake_.reset();
    ++generation_;
    sync_counters();
  }

  void fail(const std::string& reason) {
    if (stopping_) return;
    if (!connected_ || !handshake_ || !handshake_->streaming()) ++connect_failures_;
    close_connection(reason);
    set_state(SensorState::down, reason);
    spdlog::warn("laser {}: {}; reconnecting in {} ms", address_, reason, backoff_.count());
    retry_timer_.expires_after(backoff_);
    retry_timer_.async_wait([this](const error_code& ec) {
      if (!ec) connect();
    });
    backoff_ = std::min(backoff_ * 2, options_.backoff_max);
    scans_since_connect_ = 0;
  }

  void shut_down() {
    stopping_ = true;
    ++open_attempt_;  // an open in flight is closed when it comes back
    retry_timer_.cancel();
    resolver_.cancel();
    if (!connected_) {
      close_connection("driver stopped");
      set_state(SensorState::down, "driver stopped");
      return;
    }
    // Ask the sensor to stop streaming, then close once it is written or after a short grace.
    send(handshake_ ? handshake_->stop_command() : std::string("QT\n"));
    reply_timer_.expires_after(std::chrono::milliseconds(200));
    reply_timer_.async_wait([this](const error_code&) {
      close_connection("driver stopped");
      set_state(SensorState::down, "driver stopped");
    });
  }

  void sync_counters() {
    const auto& c = stream_.counters();
    dropped_scans_ = c.dropped_scans;
    dropped_replies_ = c.dropped_replies;
  }

  HokuyoDriverOptions options_;
  ScanCallback on_scan_;
  StateCallback on_state_;
  TransportEventSink* tap_;
  std::atomic<SensorState>& state_;
  std::string address_;

  asio::io_context io_;
  asio::thread_pool opener_{1};  // serial opens, which may block, off the I/O thread
  tcp::socket socket_;
  asio::serial_port serial_;
  tcp::resolver resolver_;
  asio::steady_timer reply_timer_;
  asio::steady_timer scan_timer_;
  asio::steady_timer retry_timer_;
  std::thread thread_;

  RepeatLimiter problem_log_;
  ScanStream stream_;
  std::optional<ScipHandshake> handshake_;
  std::string last_reason_;
  std::array<char, 16384> buffer_{};
  std::deque<std::string> outbox_;
  bool connected_ = false;
  bool stopping_ = false;
  bool serial_mode_ = false;
  std::uint64_t open_attempt_ = 0;
  std::uint64_t generation_ = 0;  // invalidates handlers of a closed connection
  std::chrono::milliseconds backoff_{options_.backoff_min};
  std::int64_t last_scan_mono_ns_ = 0;
  std::uint64_t scans_since_connect_ = 0;

  std::atomic<std::uint64_t> scans_{0}, dropped_scans_{0}, dropped_replies_{0}, connections_{0},
      connect_failures_{0}, stalls_{0}, bytes_received_{0};
};

HokuyoDriver::HokuyoDriver(HokuyoDriverOptions options, ScanCallback on_scan, StateCallback on_state,
                           TransportEventSink* tap)
    : session_(std::make_unique<Session>(std::move(options), std::move(on_scan), std::move(on_state), tap, state_)) {}

HokuyoDriver::~HokuyoDriver() { stop(); }

void HokuyoDriver::start() { session_->run(); }
void HokuyoDriver::stop() { session_->stop(); }
HokuyoDriverCounters HokuyoDriver::counters() const { return session_->counters(); }

std::string HokuyoDriver::parse_address(std::string_view address, HokuyoDriverOptions& options) {
  if (address.starts_with("serial://")) {
    const auto path = address.substr(9);
    if (!path.starts_with('/') || path.size() < 2)
      return "laser address '" + std::string(address) + "': expected serial:///dev/DEVICE (an absolute path)";
    options.device = std::string(path);
    return {};
  }
  options.device.clear();
  return parse_address(address, options.host, options.port);
}

std::string HokuyoDriver::parse_address(std::string_view address, std::string& host, std::uint16_t& port) {
  std::string_view rest = address;
  if (rest.starts_with("tcp://")) {
    rest.remove_prefix(6);
  } else if (rest.find("://") != std::string_view::npos) {
    return "laser address '" + std::string(address) + "': only tcp:// and serial:// are supported";
  }
  std::string_view host_part;
  std::string_view port_part;
  if (rest.starts_with('[')) {
    const auto close = rest.find(']');
    if (close == std::string_view::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
      return "laser address '" + std::string(address) + "': expected [IPv6]:port";
    }
    host_part = rest.substr(1, close - 1);
    port_part = rest.substr(close + 2);
  } else {
    const auto colon = rest.rfind(':');
    if (colon == std::string_view::npos) return "laser address '" + std::string(address) + "': no port";
    host_part = rest.substr(0, colon);
    port_part = rest.substr(colon + 1);
  }
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(port_part.data(), port_part.data() + port_part.size(), value);
  if (host_part.empty() || ec != std::errc() || ptr != port_part.data() + port_part.size() || value == 0 ||
      value > 65535) {
    return "laser address '" + std::string(address) + "': bad host or port";
  }
  host = std::string(host_part);
  port = static_cast<std::uint16_t>(value);
  return {};
}

}  // namespace ugvwatch::hokuyo
