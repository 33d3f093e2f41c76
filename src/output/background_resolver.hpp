// Looks names up on a thread of its own, so that a DNS server that does not answer delays the
// next attempt, never a datagram: the output thread only queues requests and collects answers.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "ugvwatch/output/udp_sender.hpp"

namespace ugvwatch::output::detail {

class BackgroundResolver {
 public:
  explicit BackgroundResolver(Resolver resolver);
  // Joins the thread: requests not yet started are dropped, a lookup under way is waited for.
  // getaddrinfo cannot be cancelled, so that wait is bounded instead: the thread's own DNS
  // resolver gives up after 1 s per name server (see bound_dns_lookups in the .cpp).
  ~BackgroundResolver();
  BackgroundResolver(const BackgroundResolver&) = delete;
  BackgroundResolver& operator=(const BackgroundResolver&) = delete;

  // `key` comes back with the answer (the sender passes the destination's index).
  void request(std::size_t key, config::HostPort endpoint);

  // Replaces `answers` with those finished since the last call; never waits for a lookup.
  void take(std::vector<std::pair<std::size_t, Resolution>>& answers);

 private:
  void run();

  Resolver resolver_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::pair<std::size_t, config::HostPort>> requests_;
  std::vector<std::pair<std::size_t, Resolution>> answers_;
  bool stopping_ = false;
  std::thread thread_;  // started with the first request, by the owner's thread only
};

}  // namespace ugvwatch::output::detail
