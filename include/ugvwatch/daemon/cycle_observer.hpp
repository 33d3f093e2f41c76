// A look at every cycle as the daemon processed and reported it, for a viewer (docs/view.md):
// the pipeline's result with its inputs, and the detection as sent (after tracking, with ids and
// velocities). Called on the pipeline thread after the datagram went out; it must return quickly,
// and may keep nothing it points to.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "ugvwatch/output/alarm_types.hpp"
#include "ugvwatch/pipeline/cycle.hpp"

namespace ugvwatch::daemon {

struct ObservedCycle {
  const pipeline::CycleResult& cycle;
  const output::DetectionMessage& detection;  // the humans of the cycle as reported
  std::optional<std::uint64_t> datagram_seq;  // the `seq` of the detection datagram, if one was sent
  bool tracking = false;                      // ids are track ids and velocities are set
};

using CycleObserver = std::function<void(const ObservedCycle&)>;

}  // namespace ugvwatch::daemon
