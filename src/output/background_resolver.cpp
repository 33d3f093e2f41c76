#include "background_resolver.hpp"

#include <resolv.h>

namespace ugvwatch::output::detail {

namespace {

// glibc's DNS resolver state is per thread, so this bounds the lookups of the resolver's own thread
// and nobody else's. Against name servers that do not answer, getaddrinfo otherwise waits 5 s per
// server, twice (resolv.conf's defaults: 10 s with one server, 30 s with three), longer than the
// daemon's stop deadline (the service's TimeoutStopSec=5s, docs/reliability.md); with 1 s and one attempt it gives
// up after 1 s per server (a timeout ends the search list too), so the destructor's join is short.
// Called before every lookup: res_init re-reads resolv.conf, so a name server that changes while
// the daemon runs (DHCP) is still followed.
void bound_dns_lookups() {
  if (res_init() != 0) return;  // then glibc initialises it itself, unbounded but working
  _res.retrans = 1;
  _res.retry = 1;
}

}  // namespace

BackgroundResolver::BackgroundResolver(Resolver resolver) : resolver_(std::move(resolver)) {}

BackgroundResolver::~BackgroundResolver() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void BackgroundResolver::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || !requests_.empty(); });
    if (stopping_) return;
    auto [key, endpoint] = std::move(requests_.front());
    requests_.pop_front();
    lock.unlock();
    bound_dns_lookups();
    // The thread's boundary (docs/reliability.md): a resolver that throws is a failed lookup,
    // retried like any other.
    Resolution resolution;
    try {
      resolution = resolver_(endpoint);
    } catch (const std::exception& e) {
      resolution = Resolution{{}, std::string("lookup failed: ") + e.what()};
    } catch (...) {
      resolution = Resolution{{}, "lookup failed: unknown exception"};
    }
    lock.lock();
    if (stopping_) return;
    answers_.emplace_back(key, std::move(resolution));
  }
}

void BackgroundResolver::request(std::size_t key, config::HostPort endpoint) {
  {
    std::lock_guard lock(mutex_);
    requests_.emplace_back(key, std::move(endpoint));
  }
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  wake_.notify_one();
}

void BackgroundResolver::take(std::vector<std::pair<std::size_t, Resolution>>& answers) {
  answers.clear();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the resolver is publishing; the answers come with the next call
  answers.swap(answers_);
}

}  // namespace ugvwatch::output::detail
