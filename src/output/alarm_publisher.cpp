#include "ugvwatch/output/alarm_publisher.hpp"

#include "ugvwatch/common/clock.hpp"

namespace ugvwatch::output {

AlarmPublisher::AlarmPublisher(std::string node, std::unique_ptr<UdpSender> sender, Clock clock)
    : node_(std::move(node)),
      sender_(std::move(sender)),
      clock_(clock ? std::move(clock) : Clock(realtime_ns)) {}

std::unique_ptr<UdpSender> AlarmPublisher::replace_sender(std::string node, std::unique_ptr<UdpSender> sender) {
  replaced_senders_errors_ += sender_->total_errors();
  node_ = std::move(node);
  std::swap(sender_, sender);
  return sender;
}

std::uint64_t AlarmPublisher::send_errors() const { return replaced_senders_errors_ + sender_->total_errors(); }

template <typename Message>
Result<std::size_t> AlarmPublisher::stamp_and_send(Message& message) {
  message.node = node_;  // same length every time: the message's buffer is reused
  message.seq = next_seq_;
  message.sent_ns = clock_();
  auto datagram = encoder_.encode(message);
  if (!datagram) return datagram.error();
  ++next_seq_;
  return sender_->send(*datagram);
}

Result<std::size_t> AlarmPublisher::publish(DetectionMessage& message) {
  return stamp_and_send(message);
}
Result<std::size_t> AlarmPublisher::publish(HeartbeatMessage& message) {
  return stamp_and_send(message);
}

}  // namespace ugvwatch::output
