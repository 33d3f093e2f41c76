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
Result<std::size_t> AlarmPublisher::stamp_and_send(Message& message, DocumentKind kind, std::uint64_t& topic_seq) {
  message.node = node_;  // same length every time: the message's buffer is reused
  message.seq = next_seq_;
  message.sent_ns = clock_();
  auto datagram = encoder_.encode(message);
  if (!datagram) return datagram.error();
  ++next_seq_;
  auto sent = sender_->send(*datagram);
  if (fleet_ != nullptr) {
    // The same document with its topic's number; the encoder's text of the datagram is spent.
    message.seq = topic_seq;
    if (const auto document = encoder_.encode(message)) {
      ++topic_seq;
      fleet_->offer(kind, *document);
    }
    message.seq = next_seq_ - 1;
  }
  return sent;
}

Result<std::size_t> AlarmPublisher::publish(DetectionMessage& message) {
  return stamp_and_send(message, DocumentKind::detection, next_detection_topic_seq_);
}
Result<std::size_t> AlarmPublisher::publish(HeartbeatMessage& message) {
  return stamp_and_send(message, DocumentKind::heartbeat, next_heartbeat_topic_seq_);
}

}  // namespace ugvwatch::output
