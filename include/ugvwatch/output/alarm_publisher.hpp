// One node's alarm output: stamps each message with the node name, the next sequence number and
// the time it is sent, encodes it and hands it to the sender. Detections and heartbeats share the
// one counter, so a receiver sees every datagram of the node as one numbered stream.
//
// With a fleet output (MQTT, docs/mqtt.md) the same message is encoded a second time for it with
// the `seq` of its own topic: detections and heartbeats travel on two topics, which a broker does
// not keep in one order, so each topic is numbered on its own (0, 1, 2, ... from the start of
// the process) and a subscriber tells loss from the gaps of one topic.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "ugvwatch/output/alarm_types.hpp"
#include "ugvwatch/output/datagram_encoder.hpp"
#include "ugvwatch/output/fleet_output.hpp"
#include "ugvwatch/output/result.hpp"
#include "ugvwatch/output/udp_sender.hpp"

namespace ugvwatch::output {

class AlarmPublisher {
 public:
  using Clock = std::function<std::int64_t()>;  // CLOCK_REALTIME ns

  AlarmPublisher(std::string node, std::unique_ptr<UdpSender> sender, Clock clock = {});

  // Sets node, seq and sent_ns of `message`, sends it and returns how many destinations accepted
  // it. A message that cannot be encoded is not sent and uses no sequence number.
  Result<std::size_t> publish(DetectionMessage& message);
  Result<std::size_t> publish(HeartbeatMessage& message);

  // A reload's new node name or destinations: the numbering goes on, so that receivers still see
  // one stream from a process that did not restart. Returns the sender it replaced.
  std::unique_ptr<UdpSender> replace_sender(std::string node, std::unique_ptr<UdpSender> sender);
  // Send errors over every sender this publisher had (the heartbeat's send_errors).
  [[nodiscard]] std::uint64_t send_errors() const;

  // The fleet output each message also goes to (null: none). Not owned; the caller replaces it
  // under the same lock as publish() and keeps it alive while it is set. The topics' numbering
  // goes on across replacements (a reload restarts the client, not the numbering).
  void set_fleet_output(FleetOutput* fleet) { fleet_ = fleet; }

  [[nodiscard]] std::uint64_t next_seq() const { return next_seq_; }
  [[nodiscard]] const UdpSender& sender() const { return *sender_; }
  UdpSender& sender() { return *sender_; }
  // Humans of the last detection left out for lack of room.
  [[nodiscard]] std::size_t humans_left_out() const { return encoder_.humans_left_out(); }

 private:
  template <typename Message>
  Result<std::size_t> stamp_and_send(Message& message, DocumentKind kind, std::uint64_t& topic_seq);

  std::string node_;
  std::unique_ptr<UdpSender> sender_;
  Clock clock_;
  DatagramEncoder encoder_;
  std::uint64_t next_seq_ = 0;
  std::uint64_t replaced_senders_errors_ = 0;
  FleetOutput* fleet_ = nullptr;
  std::uint64_t next_detection_topic_seq_ = 0;
  std::uint64_t next_heartbeat_topic_seq_ = 0;
};

}  // namespace ugvwatch::output
