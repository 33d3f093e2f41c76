// The publisher's second way out (docs/mqtt.md, "Topics and payloads"): the same documents as the
// datagrams, each topic numbered on its own, the datagrams' one counter untouched.
#include <catch2/catch.hpp>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/output/alarm_publisher.hpp"
#include "ugvwatch/output/datagram_parser.hpp"
#include "ugvwatch/wiring/alarm_options.hpp"

using namespace ugvwatch;

namespace {
struct RecordingFleet final : output::FleetOutput {
  std::vector<std::pair<output::DocumentKind, std::string>> documents;
  void offer(output::DocumentKind kind, std::string_view document) override { documents.emplace_back(kind, document); }
};

std::uint64_t seq_of(const std::string& document) {
  const auto parsed = output::parse_datagram(document);
  REQUIRE(parsed.ok());
  return std::visit([](const auto& m) { return m.seq; }, *parsed);
}
}  // namespace

TEST_CASE("publisher: each topic has its own seq, and the datagrams keep one counter", "[mqtt][publisher]") {
  config::AlarmSettings alarm;
  alarm.destinations = {config::parse_udp_destination("127.0.0.1:9").value()};
  output::AlarmPublisher publisher("ugv1", output::UdpSender::open(wiring::sender_options(alarm)).value(),
                                   [] { return std::int64_t{1'765'700'000'000'000'000}; });
  output::DetectionMessage detection;
  detection.fusion = "mean";
  output::HeartbeatMessage heartbeat;

  CHECK(publisher.publish(detection).ok());  // before a fleet output is set: datagram only
  RecordingFleet fleet;
  publisher.set_fleet_output(&fleet);
  for (int i = 0; i < 3; ++i) {
    CHECK(publisher.publish(detection).ok());
    CHECK(publisher.publish(detection).ok());
    CHECK(publisher.publish(heartbeat).ok());
  }
  CHECK(publisher.next_seq() == 10);  // 1 + 3 x 3 datagrams, one counter
  CHECK(heartbeat.seq == 9);          // the message keeps its datagram's number

  std::vector<std::uint64_t> detections;
  std::vector<std::uint64_t> heartbeats;
  for (const auto& [kind, document] : fleet.documents)
    (kind == output::DocumentKind::detection ? detections : heartbeats).push_back(seq_of(document));
  CHECK(detections == std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5});
  CHECK(heartbeats == std::vector<std::uint64_t>{0, 1, 2});

  // A replaced fleet output (a reload) continues the topics' numbering.
  RecordingFleet next;
  publisher.set_fleet_output(&next);
  CHECK(publisher.publish(detection).ok());
  REQUIRE(next.documents.size() == 1);
  CHECK(seq_of(next.documents[0].second) == 6);
}
