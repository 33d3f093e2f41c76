// A quick, interruptible check that a GigE Vision device answers at an IPv4 address, before
// handing the address to Aravis, whose own open blocks for 2.5 s on an absent device. That keeps
// the driver's retry loop (and stop()) responsive while the camera is unplugged.
#pragma once

#include <atomic>
#include <chrono>
#include <string>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch::camera {

// True if `address` is a dotted IPv4 address (then probe_gvcp applies).
bool is_ipv4_address(const std::string& address);

// Sends a GVCP discovery command to address:3956 and waits up to `timeout` for the acknowledgement.
// Succeeds if a device answered, else the error says why not (no answer, socket error).
Status probe_gvcp(const std::string& address, std::chrono::milliseconds timeout,
                  const std::atomic<bool>& stop_requested);

}  // namespace ugvwatch::camera
