#include "ugvwatch/view/stream_relay.hpp"

#include <nlohmann/json.hpp>

namespace ugvwatch::view {

std::optional<MessageKind> stream_message_kind(std::string_view datagram) {
  // The prefix first: a page is sent only what the daemon's encoder writes, type first.
  std::optional<MessageKind> kind;
  if (datagram.starts_with(R"({"type":"cycle",)")) {
    kind = MessageKind::cycle;
  } else if (datagram.starts_with(R"({"type":"image",)")) {
    kind = MessageKind::image;
  } else {
    return std::nullopt;
  }
  // And whole: a cut or garbled datagram would break the page's parser.
  if (!nlohmann::json::accept(datagram)) return std::nullopt;
  return kind;
}

}  // namespace ugvwatch::view
