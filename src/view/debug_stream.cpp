#include "ugvwatch/view/debug_stream.hpp"

#include <spdlog/spdlog.h>

#include "ugvwatch/common/clock.hpp"

namespace ugvwatch::view {

namespace {
output::Result<std::unique_ptr<output::UdpSender>> open_sender(const config::UdpDestination& destination) {
  output::UdpSenderOptions o;
  o.destinations = {destination};
  o.log_name.clear();  // no viewer listening is the rule, not a fault: counted in the stats only
  return output::UdpSender::open(std::move(o));
}
}  // namespace

output::Result<std::unique_ptr<DebugStream>> DebugStream::open(DebugStreamOptions options) {
  auto cycles = open_sender(options.destination);
  if (!cycles) return output::Error{"view.stream: " + cycles.error().message};
  std::unique_ptr<output::UdpSender> images;
  if (options.image_hz > 0) {
    auto opened = open_sender(options.destination);
    if (!opened) return output::Error{"view.stream: " + opened.error().message};
    images = std::move(opened).value();
  }
  return std::unique_ptr<DebugStream>(
      new DebugStream(std::move(options), std::move(cycles).value(), std::move(images)));
}

DebugStream::DebugStream(DebugStreamOptions options, std::unique_ptr<output::UdpSender> cycles,
                         std::unique_ptr<output::UdpSender> images)
    : options_(std::move(options)), cycle_sender_(std::move(cycles)), image_sender_(std::move(images)) {
  if (options_.image_hz > 0) image_pacing_.emplace(static_cast<std::int64_t>(1e9 / options_.image_hz));
  if (image_sender_) image_thread_ = std::thread([this] { run_images(); });
}

DebugStream::~DebugStream() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (image_thread_.joinable()) image_thread_.join();
}

void DebugStream::publish(const StreamedCycle& c) {
  cycle_message({c.cycle, c.detection, c.datagram_seq, c.tracking, options_.zone, std::nullopt}, text_);
  send_cycle(text_);
  if (c.cycle.frame != nullptr && image_pacing_) offer_image(*c.cycle.frame);
}

void DebugStream::send_cycle(const std::string& message) {
  if (message.size() > kMaxDatagram) {
    ++too_large_;
    return;
  }
  if (cycle_sender_->send(message) == 1) ++cycles_sent_;
  cycle_errors_ = cycle_sender_->total_errors();
}

void DebugStream::offer_image(const Frame& frame) {
  if (frame.empty() || !image_pacing_->take(frame.seq, monotonic_ns())) return;
  // The pipeline thread never waits here: with the image thread holding the lock, or busy with
  // the previous image, this one is skipped.
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || encoding_ || image_due_) {
    ++images_skipped_;
    return;
  }
  pending_ = frame;  // the pixel storage is kept from one image to the next
  image_due_ = true;
  lock.unlock();
  wake_.notify_one();
}

void DebugStream::run_images() {
  Frame working;
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || image_due_; });
    if (stopping_) return;
    std::swap(working, pending_);
    image_due_ = false;
    encoding_ = true;
    lock.unlock();
    std::string message;
    try {
      message = image_message(working, options_.image);
    } catch (const std::exception& e) {
      spdlog::warn("view.stream: camera frame {} not sent: {}", working.seq, e.what());
    }
    if (message.size() > kMaxDatagram) {
      ++too_large_;
    } else if (!message.empty() && image_sender_->send(message) == 1) {
      ++images_sent_;
    }
    image_errors_ = image_sender_->total_errors();
    lock.lock();
    encoding_ = false;
  }
}

DebugStreamStats DebugStream::stats() const {
  return {cycles_sent_.load(), images_sent_.load(), too_large_.load(), images_skipped_.load(),
          cycle_errors_.load() + image_errors_.load()};
}

}  // namespace ugvwatch::view
