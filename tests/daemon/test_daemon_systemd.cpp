// systemd integration with a real unix datagram socket standing in for systemd's notify socket:
// READY=1 and STATUS= at start, WATCHDOG=1 while the pipeline runs, none while it is stalled.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <condition_variable>
#include <cstdlib>
#include <mutex>

#include "daemon_rig.hpp"
#include "support/temp_dir.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

class NotifySocket {
 public:
  NotifySocket() {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) throw std::runtime_error("bind");
    timeval tv{0, 50'000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~NotifySocket() { ::close(fd_); }
  [[nodiscard]] std::string path() const { return path_.string(); }
  // Messages received within `duration`.
  std::vector<std::string> read_for(std::chrono::milliseconds duration) {
    std::vector<std::string> out;
    const auto until = std::chrono::steady_clock::now() + duration;
    char buffer[4096];
    while (std::chrono::steady_clock::now() < until) {
      const auto n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n > 0) out.emplace_back(buffer, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  testing::TempDir dir_;
  std::filesystem::path path_ = dir_ / "notify";
  int fd_ = -1;
};

std::size_t count_containing(const std::vector<std::string>& messages, std::string_view what) {
  return static_cast<std::size_t>(std::count_if(messages.begin(), messages.end(), [&](const std::string& m) {
    return m.find(what) != std::string::npos;
  }));
}

// Blocks the pipeline thread while `stalled` is set.
struct Stall {
  std::mutex mutex;
  std::condition_variable cv;
  bool stalled = false;
  void hook() {
    std::unique_lock lock(mutex);
    cv.wait(lock, [&] { return !stalled; });
  }
  void set(bool on) {
    {
      std::lock_guard lock(mutex);
      stalled = on;
    }
    cv.notify_all();
  }
};

}  // namespace

TEST_CASE("daemon: sd_notify READY, STATUS, and a watchdog that needs pipeline progress", "[daemon][systemd]") {
  NotifySocket notify;
  ::setenv("NOTIFY_SOCKET", notify.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "400000", 1);  // ping every 200 ms while healthy
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);

  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::walls_and_cylinders, 1));
  sensor.start();
  Stall stall;
  testing::DaemonThread daemon({}, testing::daemon_config(sensor.port(), alarms.port()));
  daemon.daemon().set_before_cycle_hook([&] { stall.hook(); });
  daemon.start();

  const auto running = notify.read_for(1500ms);
  CHECK(count_containing(running, "READY=1") == 1);
  CHECK(count_containing(running, "STATUS=") >= 1);
  CHECK(count_containing(running, "WATCHDOG=1") >= 4);

  stall.set(true);
  notify.read_for(300ms);  // a ping already due when the stall began may still arrive
  const auto stalled = notify.read_for(1200ms);
  CHECK(count_containing(stalled, "WATCHDOG=1") == 0);

  stall.set(false);
  const auto recovered = notify.read_for(1000ms);
  CHECK(count_containing(recovered, "WATCHDOG=1") >= 2);

  CHECK(daemon.stop() == 0);
  const auto stopping = notify.read_for(200ms);
  CHECK(count_containing(stopping, "STOPPING=1") == 1);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}
