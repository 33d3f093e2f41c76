// Test support: the daemon's debug stream (view.stream, docs/view.md) received on a loopback port
// by a thread of its own: a cycle message is some 10 kB, so a socket left unread for a second would
// overflow and lose them.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ugvwatch/output/datagram_receiver.hpp"

namespace ugvwatch::testing {

class DebugStreamCollector {
 public:
  DebugStreamCollector() {
    output::ReceiverOptions options;
    options.bind = output::parse_bind_address("127.0.0.1:0").value();
    auto opened = output::DatagramReceiver::open(options);
    if (!opened) throw std::runtime_error(opened.error().message);
    receiver_ = std::move(opened).value();
    thread_ = std::thread([this] {
      while (!stop_) {
        auto got = receiver_->receive(std::chrono::milliseconds(20));
        if (!got || !got.value()) continue;
        std::lock_guard lock(mutex_);
        messages_.emplace_back(got.value()->bytes);
      }
    });
  }
  ~DebugStreamCollector() {
    stop_ = true;
    thread_.join();
  }
  DebugStreamCollector(const DebugStreamCollector&) = delete;
  DebugStreamCollector& operator=(const DebugStreamCollector&) = delete;

  [[nodiscard]] std::uint16_t port() const { return receiver_->local_address().port(); }
  [[nodiscard]] std::string address() const { return "127.0.0.1:" + std::to_string(port()); }

  // What came since the last call, after `settle` for what is still on its way.
  std::vector<std::string> take(std::chrono::milliseconds settle = std::chrono::milliseconds(100)) {
    std::this_thread::sleep_for(settle);
    std::lock_guard lock(mutex_);
    return std::exchange(messages_, {});
  }

 private:
  std::unique_ptr<output::DatagramReceiver> receiver_;
  std::mutex mutex_;
  std::vector<std::string> messages_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace ugvwatch::testing
