// A second way out for the alarm documents, beside the UDP datagrams: a publisher to a broker
// (docs/mqtt.md). It gets the documents already encoded, one kind per topic, and must never make
// its caller wait for the network: the caller is the pipeline thread.
#pragma once

#include <string_view>

namespace ugvwatch::output {

enum class DocumentKind { detection, heartbeat };

class FleetOutput {
 public:
  virtual ~FleetOutput() = default;
  // Takes a copy of `document` (at most max_datagram_bytes); returns at once.
  virtual void offer(DocumentKind kind, std::string_view document) = 0;
};

}  // namespace ugvwatch::output
