// The libmosquitto handle as both the daemon's publisher and the listen client's subscriber make
// it: library set up once per process, MQTT 3.1.1, credentials and TLS from BrokerOptions, and
// the library told that our own threads drive it (mosquitto_threaded_set), so that a publish from
// another thread only queues the packet and wakes the network loop instead of writing itself.
#pragma once

#include <mosquitto.h>

#include <memory>
#include <string>
#include <string_view>

#include "ugvwatch/mqtt/broker_options.hpp"
#include "ugvwatch/output/result.hpp"

namespace ugvwatch::mqtt::detail {

struct MosquittoDeleter {
  void operator()(mosquitto* client) const { mosquitto_destroy(client); }
};
using MosquittoPtr = std::unique_ptr<mosquitto, MosquittoDeleter>;

// A client with `client_id` whose callbacks get `owner`; an error names what is wrong (a TLS file
// that cannot be read, ...).
output::Result<MosquittoPtr> make_client(const BrokerOptions& options, const std::string& client_id, void* owner);

// What a libmosquitto return code means, with the system's reason for MOSQ_ERR_ERRNO (read errno
// right after the call that failed).
std::string describe_failure(int rc, int saved_errno);
// How describe_refusal() begins: a refusal by the broker (credentials, ...), not by the network.
inline constexpr std::string_view refused_prefix = "the broker refused the connection: ";
// Why a broker refused a CONNECT (its CONNACK code), with what to check for a credentials refusal.
std::string describe_refusal(int connack_code);

}  // namespace ugvwatch::mqtt::detail
