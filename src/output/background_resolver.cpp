#include "background_resolver.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>

namespace ugvwatch::output::detail {

struct BackgroundResolver::State {
  explicit State(Resolver r) : resolver(std::move(r)) {}
  Resolver resolver;
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::pair<std::size_t, config::HostPort>> requests;
  std::vector<std::pair<std::size_t, Resolution>> answers;
  bool stopping = false;
  bool looking_up = false;
};

void BackgroundResolver::run(const std::shared_ptr<State>& state) {
  std::unique_lock lock(state->mutex);
  while (true) {
    state->wake.wait(lock, [&] { return state->stopping || !state->requests.empty(); });
    if (state->stopping) return;
    auto [key, endpoint] = std::move(state->requests.front());
    state->requests.pop_front();
    state->looking_up = true;
    lock.unlock();
    // The thread's boundary (docs/reliability.md): a resolver that throws is a failed lookup,
    // retried like any other.
    Resolution resolution;
    try {
      resolution = state->resolver(endpoint);
    } catch (const std::exception& e) {
      resolution = Resolution{{}, std::string("lookup failed: ") + e.what()};
    } catch (...) {
      resolution = Resolution{{}, "lookup failed: unknown exception"};
    }
    lock.lock();
    state->looking_up = false;
    if (state->stopping) return;
    state->answers.emplace_back(key, std::move(resolution));
  }
}

BackgroundResolver::BackgroundResolver(Resolver resolver)
    : state_(std::make_shared<State>(std::move(resolver))) {}

BackgroundResolver::~BackgroundResolver() {
  bool busy = false;
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
    busy = state_->looking_up;
  }
  state_->wake.notify_all();
  if (!thread_.joinable()) return;
  if (busy)
    thread_.detach();  // it holds its own reference to the state
  else
    thread_.join();
}

void BackgroundResolver::request(std::size_t key, config::HostPort endpoint) {
  {
    std::lock_guard lock(state_->mutex);
    state_->requests.emplace_back(key, std::move(endpoint));
  }
  if (!thread_.joinable()) thread_ = std::thread([state = state_] { run(state); });
  state_->wake.notify_one();
}

void BackgroundResolver::take(std::vector<std::pair<std::size_t, Resolution>>& answers) {
  answers.clear();
  std::unique_lock lock(state_->mutex, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the resolver is publishing; the answers come with the next call
  answers.swap(state_->answers);
}

}  // namespace ugvwatch::output::detail
