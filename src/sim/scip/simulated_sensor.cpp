#include "ugvwatch/sim/simulated_sensor.hpp"

#include <fcntl.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <vector>

#include <boost/asio.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/unique_fd.hpp"
#include "ugvwatch/hokuyo/scan_decoder.hpp"
#include "ugvwatch/hokuyo/scip_codec.hpp"
#include "ugvwatch/sim/scip_replies.hpp"

namespace ugvwatch::sim {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using boost::system::error_code;
using steady = std::chrono::steady_clock;

namespace {

constexpr std::uint32_t kWrapMask = 0xFFFFFFu;
// A device's send FIFO: what a host does not read is lost, not queued without bound.
constexpr std::size_t kMaxQueuedBytes = 256 * 1024;
constexpr int kMaxUnreadOnPty = 16 * 1024;

struct Pty {
  UniqueFd master;
  UniqueFd slave;  // held open, so the master never reads EIO while no host has the device open
  std::string name;
};

// A raw pseudo-terminal: no echo, no line editing, no CR/LF translation, as a CDC-ACM line.
Pty open_pty() {
  int master = -1;
  int slave = -1;
  char name[128] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0)
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  Pty pty{UniqueFd(master), UniqueFd(slave), name};
  termios tio{};
  ::tcgetattr(slave, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave, TCSANOW, &tio);
  // Not inherited by processes the owner starts (a driver under test must see the hang-up).
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  return pty;
}

// Points `link` at `target` in one step (a new link renamed over the old), as udev re-points a
// /dev/serial/by-id name: a reader never finds the name missing or half-made.
void point_link(const std::string& link, const std::string& target) {
  const auto temporary = link + ".new";
  std::error_code ec;
  std::filesystem::remove(temporary, ec);
  std::filesystem::create_symlink(target, temporary);
  std::filesystem::rename(temporary, link);
}

struct Stream {
  hokuyo::ScanRequest request;
  std::string tag;
  int remaining = 0;  // for a counted request; 0 = unlimited
  int skipped = 0;
};

}  // namespace

class SimulatedSensor::Impl {
 public:
  Impl(SimulatedSensorOptions options, std::unique_ptr<ScanSource> source)
      : options_(std::move(options)),
        source_(std::move(source)),
        acceptor_(io_),
        scan_timer_(io_),
        replug_timer_(io_),
        rng_(options_.seed),
        period_ns_(sim::scan_period_ns(options_.sensor)),
        ranges_(step_count(options_.sensor)),
        intensities_(step_count(options_.sensor)) {
    validate(options_.sensor);
    boot();
  }

  void start() {
    if (!options_.pty_link.empty()) {
      plug(open_pty());
      schedule_scan();
      thread_ = std::thread([this] { io_.run(); });
      return;
    }
    const auto address = asio::ip::make_address(options_.bind_address);
    const tcp::endpoint endpoint(address, options_.port);
    acceptor_.open(endpoint.protocol());
    // Not inherited by processes the owner starts (a daemon under test must not hold the port).
    ::fcntl(acceptor_.native_handle(), F_SETFD, FD_CLOEXEC);
    acceptor_.set_option(tcp::acceptor::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen();
    port_ = acceptor_.local_endpoint().port();
    accept();
    schedule_scan();
    thread_ = std::thread([this] { io_.run(); });
  }

  void stop() {
    if (!thread_.joinable()) return;
    asio::post(io_, [this] {
      error_code ignored;
      acceptor_.close(ignored);
      scan_timer_.cancel();
      replug_timer_.cancel();
      stopped_ = true;
      close_client();
      spare_pty_.reset();
      io_.stop();
    });
    thread_.join();
  }

  std::string pty_name() const {
    std::lock_guard lock(counters_mutex_);
    return pty_name_;
  }

  std::int64_t scan_start_realtime_ns(std::uint64_t index) const {
    std::lock_guard lock(counters_mutex_);
    const auto since_boot = std::chrono::duration_cast<std::chrono::nanoseconds>(scan_start(index) - boot_time_);
    return boot_realtime_ns_ + since_boot.count();
  }

  void drop_client() {
    asio::post(io_, [this] { close_client(); });
  }

  std::uint16_t port() const { return port_; }

  SimulatedSensorCounters counters() const {
    std::lock_guard lock(counters_mutex_);
    return counters_;
  }

  std::uint32_t device_ms_of_scan(std::uint64_t index) const {
    std::lock_guard lock(counters_mutex_);
    return device_ms_of_scan_unlocked(index);
  }

  std::int64_t period_ns() const { return period_ns_; }

 private:
  // --- clock -------------------------------------------------------------------------------
  void boot() {
    std::lock_guard lock(counters_mutex_);
    boot_time_ = steady::now();
    boot_realtime_ns_ = realtime_ns();
    clock_initial_ms_ = booted_once_ ? 0 : options_.clock.initial_ms;  // a reboot restarts the counter
    booted_once_ = true;
  }

  double rate() const { return 1.0 + options_.clock.drift_ppm * 1e-6; }

  std::uint32_t device_ms_now() const {
    const auto elapsed = std::chrono::duration<double, std::nano>(steady::now() - boot_time_).count();
    return static_cast<std::uint32_t>(
        (clock_initial_ms_ + static_cast<std::uint64_t>(elapsed * rate() / 1e6)) & kWrapMask);
  }

  // Host time at which scan `index` (counted from boot) starts.
  steady::time_point scan_start(std::uint64_t index) const {
    const double ns = static_cast<double>(index) * static_cast<double>(period_ns_) / rate();
    return boot_time_ + std::chrono::nanoseconds(static_cast<std::int64_t>(ns));
  }

  std::uint64_t scans_started_by(steady::time_point t) const {
    if (t < boot_time_) return 0;
    const auto ns = std::chrono::duration<double, std::nano>(t - boot_time_).count() * rate();
    return static_cast<std::uint64_t>(ns / static_cast<double>(period_ns_));
  }

  // --- connections -------------------------------------------------------------------------
  void accept() {
    acceptor_.async_accept([this](const error_code& ec, tcp::socket socket) {
      if (ec) return;
      if (steady::now() < booting_until_) {
        // Still booting: the sensor is not listening yet.
        error_code ignored;
        socket.close(ignored);
      } else {
        close_client();  // the sensor serves one client; a new one replaces it
        socket_.emplace(std::move(socket));
        ::fcntl(socket_->native_handle(), F_SETFD, FD_CLOEXEC);
        socket_->set_option(tcp::no_delay(true));
        ++client_generation_;
        scans_on_connection_ = 0;
        line_.clear();
        {
          std::lock_guard lock(counters_mutex_);
          ++counters_.connections;
        }
        read();
      }
      accept();
    });
  }

  // --- the pty: a device plugged in, then unplugged ------------------------------------------
  void plug(Pty pty) {
    point_link(options_.pty_link, pty.name);
    pty_slave_ = std::move(pty.slave);
    pty_.emplace(io_, pty.master.release());
    {
      std::lock_guard lock(counters_mutex_);
      pty_name_ = pty.name;
      ++counters_.connections;
    }
    ++client_generation_;
    scans_on_connection_ = 0;
    line_.clear();
    read();
  }

  void unplug() {
    // The next pty is taken before this one is given back, so that the device comes back under
    // another number, as a replugged USB scanner does: only the link finds it.
    if (!stopped_) {
      try {
        spare_pty_ = open_pty();
      } catch (const std::exception&) {
        spare_pty_.reset();
      }
    }
    error_code ignored;
    pty_->close(ignored);
    pty_.reset();
    pty_slave_.reset();
    std::error_code link_ec;
    std::filesystem::remove(options_.pty_link, link_ec);
    {
      std::lock_guard lock(counters_mutex_);
      pty_name_.clear();
    }
    if (stopped_) return;
    replug_timer_.expires_after(std::chrono::milliseconds(options_.faults.replug_ms));
    replug_timer_.async_wait([this](const error_code& ec) {
      if (ec || stopped_ || pty_) return;
      try {
        plug(spare_pty_ ? std::move(*spare_pty_) : open_pty());
      } catch (const std::exception&) {
      }
      spare_pty_.reset();
    });
  }

  bool has_client() const { return socket_.has_value() || pty_.has_value(); }

  void close_client() {
    if (!has_client()) return;
    if (pty_) {
      unplug();
    } else {
      error_code ignored;
      socket_->shutdown(tcp::socket::shutdown_both, ignored);
      socket_->close(ignored);
      socket_.reset();
    }
    ++client_generation_;
    stream_.reset();
    outbox_.clear();
    writing_ = false;
    // Like the real sensor, a lost client stops the measurement but leaves the motor running.
    laser_on_ = false;
    time_adjust_ = false;
  }

  template <typename Handler>
  void read_some(Handler&& handler) {
    if (pty_) {
      pty_->async_read_some(asio::buffer(read_buffer_), std::forward<Handler>(handler));
    } else {
      socket_->async_read_some(asio::buffer(read_buffer_), std::forward<Handler>(handler));
    }
  }

  template <typename Handler>
  void write_all(const std::string& bytes, Handler&& handler) {
    if (pty_) {
      asio::async_write(*pty_, asio::buffer(bytes), std::forward<Handler>(handler));
    } else {
      asio::async_write(*socket_, asio::buffer(bytes), std::forward<Handler>(handler));
    }
  }

  void read() {
    read_some([this, generation = client_generation_](const error_code& ec, std::size_t n) {
      if (generation != client_generation_) return;
      if (ec) return close_client();
      for (std::size_t i = 0; i < n; ++i) {
        const char c = read_buffer_[i];
        if (c == '\n' || c == '\r') {
          if (!line_.empty()) handle_command(line_);
          line_.clear();
        } else if (line_.size() < 64) {
          line_.push_back(c);
        }
      }
      if (has_client() && generation == client_generation_) read();
    });
  }

  // --- commands ----------------------------------------------------------------------------
  void handle_command(const std::string& echo) {
    {
      std::lock_guard lock(counters_mutex_);
      ++counters_.commands;
    }
    const auto body = echo.substr(0, echo.find(';'));
    const auto command = body.substr(0, std::min<std::size_t>(2, body.size()));
    if (body == "SCIP2.0") return send(echo + "\n0\n\n");
    if (body == "VV") return send(info_reply(echo, version_fields(options_.sensor)));
    if (body == "PP") return send(info_reply(echo, parameter_fields(options_.sensor)));
    if (body == "II") return send(info_reply(echo, state_fields()));
    if (body == "BM") {
      const bool was_on = laser_on_;
      laser_on_ = true;
      return send(status_reply(echo, was_on ? "02" : "00"));
    }
    if (body == "QT") {
      stream_.reset();
      laser_on_ = false;
      return send(status_reply(echo, "00"));
    }
    if (body == "RS") {
      stream_.reset();
      laser_on_ = false;
      time_adjust_ = false;
      return send(status_reply(echo, "00"));
    }
    if (command == "TM") return handle_time(echo, body);
    if (hokuyo::is_scan_command(command)) {
      if (!options_.has_intensities && (command == "ME" || command == "GE")) return send(status_reply(echo, "0E"));
      return handle_scan_command(echo, body);
    }
    send(status_reply(echo, "0E"));
  }

  std::vector<std::pair<std::string, std::string>> state_fields() const {
    std::string stamp;
    hokuyo::encode_value(device_ms_now(), 4, stamp);
    return {{"MODL", options_.sensor.model},
            {"LASR", laser_on_ ? "ON" : "OFF"},
            {"SCSP", "Standard motor speed(" + std::to_string(options_.sensor.rpm) + "[rpm])"},
            {"MESM", "Measuring by Normal Mode"},
            {"SBPS", "Ethernet 100 [Mbps]"},
            {"TIME", stamp},
            {"STAT", "Stable 000 no error."}};
  }

  void handle_time(const std::string& echo, const std::string& body) {
    if (options_.faults.refuse_time_sync) return send(status_reply(echo, "0E"));
    if (body == "TM0") {
      if (stream_) return send(status_reply(echo, "04"));
      const bool was = time_adjust_;
      time_adjust_ = true;
      return send(status_reply(echo, was ? "02" : "00"));
    }
    if (body == "TM1") {
      if (!time_adjust_) return send(status_reply(echo, "03"));
      return send(time_reply(echo, device_ms_now()));
    }
    if (body == "TM2") {
      const bool was = time_adjust_;
      time_adjust_ = false;
      return send(status_reply(echo, was ? "00" : "03"));
    }
    send(status_reply(echo, "01"));
  }

  void handle_scan_command(const std::string& echo, const std::string& body) {
    const auto command = body.substr(0, 2);
    const auto request = hokuyo::parse_scan_echo(body);
    if (!request) return send(status_reply(echo, "01"));
    // Steps outside AMIN..AMAX: "04", the sensor's "start or end step out of range".
    if (request->start_step < options_.sensor.first_step || request->end_step > options_.sensor.last_step)
      return send(status_reply(echo, "04"));
    if (time_adjust_) return send(status_reply(echo, "0F"));
    laser_on_ = true;  // the sensor switches the laser on for a measurement
    if (!request->streaming()) {
      const auto now = steady::now();
      const auto index = scans_started_by(now);
      std::string out;
      encode_scan(out, echo, "00", index == 0 ? 0 : index - 1, *request);
      return send(std::move(out));
    }
    send(status_reply(echo, "00"));
    Stream s;
    s.request = *request;
    s.tag = echo.size() > body.size() ? echo.substr(body.size()) : std::string();
    s.remaining = request->remaining_scans;
    stream_ = s;
  }

  // --- scans -------------------------------------------------------------------------------
  void schedule_scan() {
    // A scan's reply leaves when the scan is complete: at the start of the next one.
    const auto next_index = scans_started_by(steady::now()) + 1;
    scan_timer_.expires_at(scan_start(next_index));
    scan_timer_.async_wait([this, next_index](const error_code& ec) {
      if (ec) return;
      on_scan_complete(next_index - 1);
      schedule_scan();
    });
  }

  void on_scan_complete(std::uint64_t index) {
    if (!has_client() || !stream_ || !laser_on_) return;
    if (steady::now() < stalled_until_) return;
    auto& s = *stream_;
    if (s.request.interval > 0 && s.skipped++ % (s.request.interval + 1) != 0) return;

    const auto& faults = options_.faults;
    ++scans_on_connection_;
    const auto n = scans_on_connection_;
    if (faults.reboot_after && n > faults.reboot_after) return reboot();
    if (faults.disconnect_after && n > faults.disconnect_after) return close_client();
    if (faults.stall_after && n == faults.stall_after + 1 && faults.stall_ms > 0) {
      stalled_until_ = steady::now() + std::chrono::milliseconds(faults.stall_ms);
      return;
    }

    std::string echo = s.request.command;
    char fields[64];
    std::snprintf(fields, sizeof fields, "%04d%04d%02d%01d%02d", s.request.start_step, s.request.end_step,
                  s.request.cluster, s.request.interval, s.remaining > 0 ? s.remaining - 1 : 0);
    echo += fields;
    echo += s.tag;

    std::string out;
    if (faults.garbage_every && n % faults.garbage_every == 0) {
      std::uniform_int_distribution<int> byte(0, 255);
      std::uniform_int_distribution<int> length(1, 40);
      for (int i = length(rng_); i > 0; --i) out.push_back(static_cast<char>(byte(rng_)));
    }
    const auto reply_start = out.size();
    if (!source_->fill(index, ranges_, intensities_)) return;  // source exhausted: nothing more to send
    encode_scan(out, echo, "99", index, s.request);
    {
      std::lock_guard lock(counters_mutex_);
      ++counters_.scans_sent;
    }
    if (faults.bad_checksum_every && n % faults.bad_checksum_every == 0) {
      // Flip one data character into another valid one: only the checksum can tell.
      const auto pos = out.find('\n', out.find('\n', out.find('\n', reply_start) + 1) + 1) + 3;
      out[pos] = out[pos] == '0' ? '1' : '0';
      std::lock_guard lock(counters_mutex_);
      ++counters_.corrupted_scans;
    }
    if (faults.truncate_every && n % faults.truncate_every == 0) {
      out.resize(reply_start + (out.size() - reply_start) / 2);
      std::lock_guard lock(counters_mutex_);
      ++counters_.corrupted_scans;
    }
    send(std::move(out));

    if (s.remaining > 0 && --s.remaining == 0) stream_.reset();
  }

  void encode_scan(std::string& out, const std::string& echo, std::string_view status, std::uint64_t index,
                   const hokuyo::ScanRequest& request) {
    if (status == "00" && !source_->fill(index, ranges_, intensities_)) return send_status(out, echo, "10");
    // Cluster the requested steps as the sensor does: the minimum valid range of each group.
    values_.clear();
    values_intensity_.clear();
    for (int step = request.start_step; step <= request.end_step; step += request.cluster) {
      std::uint32_t r = 0;
      std::uint32_t in = 0;
      for (int k = step; k < std::min(step + request.cluster, request.end_step + 1); ++k) {
        const auto v = ranges_[static_cast<std::size_t>(k)];
        if (r == 0 || (v >= 23 && (r < 23 || v < r))) {
          r = v;
          in = intensities_[static_cast<std::size_t>(k)];
        }
      }
      values_.push_back(r);
      values_intensity_.push_back(in);
    }
    append_scan_reply(out, echo, status, device_ms_of_scan_unlocked(index), values_, values_intensity_,
                      {request.encoding_width(), request.with_intensity()});
  }

  void send_status(std::string& out, const std::string& echo, std::string_view status) {
    out += status_reply(echo, status);
  }

  // Scan periods need not be whole milliseconds (450 rpm: 133.3 ms): the counter is the floor of
  // the exact start time.
  std::uint32_t device_ms_of_scan_unlocked(std::uint64_t index) const {
    const auto ms = static_cast<std::uint64_t>(index) * static_cast<std::uint64_t>(period_ns_) / 1'000'000;
    return static_cast<std::uint32_t>((clock_initial_ms_ + ms) & kWrapMask);
  }

  void reboot() {
    close_client();
    {
      std::lock_guard lock(counters_mutex_);
      ++counters_.reboots;
    }
    booting_until_ = steady::now() + std::chrono::milliseconds(options_.faults.boot_ms);
    stalled_until_ = {};
    boot();
    scan_timer_.cancel();
    schedule_scan();
  }

  // --- writing -----------------------------------------------------------------------------
  void send(std::string bytes) {
    if (!has_client() || bytes.empty()) return;
    std::size_t queued = 0;
    for (const auto& piece : outbox_) queued += piece.bytes.size();
    if (queued + bytes.size() > kMaxQueuedBytes) return;  // nobody reads the device: the bytes are lost
    if (pty_) {
      // A USB scanner streams whether or not its host reads; what the host leaves unread is lost,
      // not delivered late to whoever opens the device next.
      int unread = 0;
      if (::ioctl(pty_slave_.get(), FIONREAD, &unread) == 0 && unread > kMaxUnreadOnPty) return;
    }
    if (!options_.faults.split_writes) {
      outbox_.push_back({std::move(bytes), false});
    } else {
      std::uniform_int_distribution<std::size_t> piece(1, 80);
      std::bernoulli_distribution pause(0.1);
      for (std::size_t pos = 0; pos < bytes.size();) {
        const auto n = std::min(piece(rng_), bytes.size() - pos);
        outbox_.push_back({bytes.substr(pos, n), pause(rng_)});
        pos += n;
      }
    }
    if (!writing_) write_next();
  }

  void write_next() {
    if (outbox_.empty() || !has_client()) {
      writing_ = false;
      return;
    }
    writing_ = true;
    if (outbox_.front().pause_before) {
      outbox_.front().pause_before = false;
      auto timer = std::make_shared<asio::steady_timer>(io_, std::chrono::milliseconds(1));
      timer->async_wait([this, timer, generation = client_generation_](const error_code&) {
        if (generation == client_generation_) write_next();
      });
      return;
    }
    write_all(outbox_.front().bytes, [this, generation = client_generation_](const error_code& ec, std::size_t) {
                        if (generation != client_generation_) return;
                        if (ec) return close_client();
                        outbox_.pop_front();
                        write_next();
                      });
  }

  struct Piece {
    std::string bytes;
    bool pause_before;
  };

  SimulatedSensorOptions options_;
  std::unique_ptr<ScanSource> source_;
  asio::io_context io_;
  tcp::acceptor acceptor_;
  asio::steady_timer scan_timer_;
  std::optional<tcp::socket> socket_;
  asio::steady_timer replug_timer_;
  std::optional<asio::posix::stream_descriptor> pty_;
  UniqueFd pty_slave_;
  std::optional<Pty> spare_pty_;
  std::string pty_name_;  // guarded by counters_mutex_
  bool stopped_ = false;
  std::thread thread_;
  std::uint16_t port_ = 0;
  std::mt19937_64 rng_;

  steady::time_point boot_time_;
  std::int64_t boot_realtime_ns_ = 0;
  std::uint64_t clock_initial_ms_ = 0;
  bool booted_once_ = false;
  steady::time_point booting_until_{};
  steady::time_point stalled_until_{};

  std::uint64_t client_generation_ = 0;
  std::uint64_t scans_on_connection_ = 0;
  std::array<char, 1024> read_buffer_{};
  std::string line_;
  std::deque<Piece> outbox_;
  bool writing_ = false;
  bool laser_on_ = false;
  bool time_adjust_ = false;
  std::optional<Stream> stream_;

  std::int64_t period_ns_;
  std::vector<std::uint32_t> ranges_;
  std::vector<std::uint32_t> intensities_;
  std::vector<std::uint32_t> values_;
  std::vector<std::uint32_t> values_intensity_;

  mutable std::mutex counters_mutex_;
  SimulatedSensorCounters counters_;
};

SimulatedSensor::SimulatedSensor(SimulatedSensorOptions options, std::unique_ptr<ScanSource> source)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(source))) {}
SimulatedSensor::~SimulatedSensor() { stop(); }
void SimulatedSensor::start() { impl_->start(); }
void SimulatedSensor::stop() { impl_->stop(); }
std::uint16_t SimulatedSensor::port() const { return impl_->port(); }
SimulatedSensorCounters SimulatedSensor::counters() const { return impl_->counters(); }
void SimulatedSensor::drop_client() { impl_->drop_client(); }
std::string SimulatedSensor::pty_name() const { return impl_->pty_name(); }
std::int64_t SimulatedSensor::scan_start_realtime_ns(std::uint64_t index) const {
  return impl_->scan_start_realtime_ns(index);
}
std::uint32_t SimulatedSensor::device_ms_of_scan(std::uint64_t index) const { return impl_->device_ms_of_scan(index); }
std::int64_t SimulatedSensor::scan_period_ns() const { return impl_->period_ns(); }

}  // namespace ugvwatch::sim
