// The viewer's side of the daemon's debug stream (docs/view.md, "A running daemon"): which page
// message a datagram is, so that `ugvwatch view` relays what the daemon sent and nothing else.
#pragma once

#include <optional>
#include <string_view>

#include "ugvwatch/view/view_server.hpp"

namespace ugvwatch::view {

// The kind of a debug-stream datagram: a JSON object whose first member is "type", "cycle" or
// "image", as DebugStream writes them; nullopt for anything else (it is not relayed).
[[nodiscard]] std::optional<MessageKind> stream_message_kind(std::string_view datagram);

}  // namespace ugvwatch::view
