// The laser path allocates nothing once warm (docs/design.md, "Memory"): ugvwatchd in this process
// against `ugvwatch sim` in another, laser-only, every cycle sent as a datagram, its heartbeat on.
// This binary replaces operator new: while armed, every allocation on any thread of the process is
// counted, from the scan arriving at the driver to the datagram sent, logging included. Built only
// without sanitizers, whose runtimes own the allocator.
#include <arpa/inet.h>
#include <execinfo.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "daemon_rig.hpp"
#include "support/sim_process.hpp"

namespace {

std::atomic<bool> g_armed{false};
std::atomic<std::uint64_t> g_allocations{0};

// Where the first allocations happened, for the failure message (filled without allocating).
// Each distinct call stack once, with how often it allocated.
struct Site {
  std::size_t bytes = 0;
  pid_t thread = 0;
  int depth = 0;
  std::array<void*, 24> frames{};
  std::uint64_t times = 0;
};
constexpr int kSites = 12;
std::array<Site, kSites> g_sites;
int g_used_sites = 0;
std::atomic_flag g_sites_lock = ATOMIC_FLAG_INIT;
thread_local bool t_in_hook = false;

void count(std::size_t bytes) noexcept {
  if (!g_armed.load(std::memory_order_relaxed) || t_in_hook) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  t_in_hook = true;
  Site here;
  here.bytes = bytes;
  here.thread = static_cast<pid_t>(::gettid());
  here.depth = ::backtrace(here.frames.data(), static_cast<int>(here.frames.size()));
  while (g_sites_lock.test_and_set(std::memory_order_acquire)) {
  }
  bool known = false;
  for (int i = 0; i < g_used_sites && !known; ++i) {
    auto& site = g_sites[static_cast<std::size_t>(i)];
    if (site.depth == here.depth && site.frames == here.frames) {
      ++site.times;
      known = true;
    }
  }
  if (!known && g_used_sites < kSites) {
    here.times = 1;
    g_sites[static_cast<std::size_t>(g_used_sites++)] = here;
  }
  g_sites_lock.clear(std::memory_order_release);
  t_in_hook = false;
}

void* allocate(std::size_t bytes) {
  count(bytes);
  if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t bytes, std::align_val_t alignment) {
  count(bytes);
  const auto a = static_cast<std::size_t>(alignment);
  if (void* p = std::aligned_alloc(a, (bytes + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  count(bytes);
  return std::malloc(bytes == 0 ? 1 : bytes);
}
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept {
  count(bytes);
  return std::malloc(bytes == 0 ? 1 : bytes);
}
void* operator new(std::size_t bytes, std::align_val_t a) { return allocate_aligned(bytes, a); }
void* operator new[](std::size_t bytes, std::align_val_t a) { return allocate_aligned(bytes, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

std::string describe_sites() {
  std::ostringstream out;
  for (int i = 0; i < g_used_sites; ++i) {
    const auto& site = g_sites[static_cast<std::size_t>(i)];
    out << site.times << " allocation(s), the first of " << site.bytes << " bytes on thread " << site.thread
        << ", from:\n";
    char** symbols = ::backtrace_symbols(site.frames.data(), site.depth);
    for (int f = 1; f < site.depth && symbols != nullptr; ++f) out << "  " << symbols[f] << "\n";
    std::free(symbols);
  }
  return out.str();
}

// Reads the datagrams into one buffer with plain POSIX calls, so that the receiving side
// allocates nothing either.
class QuietReceiver {
 public:
  QuietReceiver() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof at;
    timeval timeout{0, 50'000};
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&at), &length) != 0 ||
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout) != 0) {
      throw std::runtime_error("cannot open the receiving socket");
    }
    port_ = ntohs(at.sin_port);
    thread_ = std::thread([this] {
      while (!stop_) {
        if (::recv(fd_, buffer_.data(), buffer_.size(), 0) > 0) ++datagrams_;
      }
    });
  }
  ~QuietReceiver() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  QuietReceiver(const QuietReceiver&) = delete;
  QuietReceiver& operator=(const QuietReceiver&) = delete;
  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::uint64_t datagrams() const { return datagrams_; }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::array<char, 65536> buffer_{};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> datagrams_{0};
  std::thread thread_;
};

// 1000 laser-only cycles after warm-up, counted; `extra` adds configuration overrides. With
// `stall`, the pipeline thread stops once for that long in the middle of the count, so that the
// scans pile up into a backlog deeper than any of the warm-up, and then drains it.
void check_no_allocations(std::vector<std::string> extra = {},
                          std::chrono::milliseconds stall = std::chrono::milliseconds(0)) {
  testing::SimProcess sensor({}, 90);
  QuietReceiver alarms;
  extra.push_back("alarm.send_empty=true");
  auto config = testing::daemon_config(sensor.port(), alarms.port(), extra);
  testing::DaemonThread daemon({}, config);
  std::atomic<bool> stall_now{false};
  std::atomic<bool> stalled{false};
  daemon.daemon().set_before_cycle_hook([&] {
    if (stall_now.exchange(false)) {
      std::this_thread::sleep_for(stall);
      stalled = true;
    }
  });
  // A backtrace loads its unwinder once, allocating: not inside the measurement.
  std::array<void*, 4> warm{};
  ::backtrace(warm.data(), static_cast<int>(warm.size()));
  daemon.start();

  // Warm-up: connected, streaming, heartbeats sent, every buffer at its working size.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (daemon.daemon().cycles() < 400 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(50ms);
  REQUIRE(daemon.daemon().cycles() >= 400);

  const auto first = daemon.daemon().cycles();
  const auto datagrams_before = alarms.datagrams();
  g_armed = true;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (daemon.daemon().cycles() < first + 1000 && std::chrono::steady_clock::now() < until) {
    if (stall.count() > 0 && !stalled && daemon.daemon().cycles() > first + 300) stall_now = true;
    std::this_thread::sleep_for(50ms);
  }
  g_armed = false;
  if (stall.count() > 0) CHECK(stalled);
  const auto cycles = daemon.daemon().cycles() - first;
  const auto datagrams = alarms.datagrams() - datagrams_before;
  CHECK(daemon.stop() == 0);

  REQUIRE(cycles >= 1000);
  CHECK(datagrams >= 1000);  // every cycle sent (send_empty), and the heartbeats beside them
  INFO(describe_sites());
  CHECK(g_allocations.load() == 0);
}

}  // namespace

TEST_CASE("daemon: 1000 laser-only cycles after warm-up allocate nothing on any thread, a deeper backlog included",
          "[daemon][memory]") {
  // Among them the pipeline thread stops once for 600 ms: 24 scans pile up at 40 Hz, where the
  // warm-up's deepest backlog was a scan or two. Each is taken out of the queue into the
  // synchronizer, which pays the queue's slot with storage of its own.
  check_no_allocations({}, std::chrono::milliseconds(600));
}

TEST_CASE("daemon: a model that reads the clusters' context allocates nothing per cycle either",
          "[daemon][memory]") {
  // A small proposed_context model: its trees read both context features and two shape features,
  // so the detector computes the context of every cluster of every scan.
  const auto path = std::filesystem::temp_directory_path() /
                    ("ugvwatch-context-model-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream model(path);
    model << "ugvwatch-laser-model 1\n"
             "feature_set proposed_context\n"
             "rounds 3\n"
             "platt_a -1.5\n"
             "platt_b 0\n"
             "used_features 3 16 63 64\n"
             "weak split 63 0.5 leaf -0.5 split 64 0.6 leaf 0.7 leaf -0.2\n"
             "weak split 3 0.3 leaf 0.4 leaf -0.6\n"
             "weak split 16 0.05 split 64 1.5 leaf 0.3 leaf -0.1 leaf -0.4\n";
  }
  check_no_allocations({"laser_model.path=\"" + path.string() + "\""});
  std::filesystem::remove(path);
}
