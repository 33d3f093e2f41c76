// The [view] section (docs/configuration.md, "[view]"): the debug stream is off by default and goes
// to the loopback only, since it has no authentication.
#include "test_support.hpp"
#include "ugvwatch/config/address.hpp"
#include "ugvwatch/config/changes.hpp"
#include "ugvwatch/config/load.hpp"

using namespace ugvwatch::config;
using ugvwatch::config::testing::line_of;
using ugvwatch::config::testing::only_error;
using ugvwatch::config::testing::where;

TEST_CASE("config: [view] is off by default, and a loopback stream is taken as written", "[config][view]") {
  const Config c;
  CHECK(c.view.stream.empty());
  CHECK(c.view.image_hz == 5.0);
  CHECK(c.view.image_width == 320);
  for (const auto* stream : {"127.0.0.1:5610", "127.3.2.1:9", "[::1]:5610"}) {
    const auto parsed = parse_config(std::string("[view]\nstream = \"") + stream + "\"\n", "u.toml");
    INFO(stream);
    REQUIRE(parsed.ok());
    CHECK(parsed.value().view.stream == stream);
  }
}

TEST_CASE("config: a debug stream off the loopback is refused, naming the key, the line and the way out",
          "[config][view]") {
  for (const auto* stream : {"192.168.0.10:5610", "[fd00::1]:5610", "base.local:5610", "239.1.1.1:5610"}) {
    const std::string text = std::string("[view]\nimage_hz = 2\nstream = \"") + stream + "\"\n";
    INFO(stream);
    const auto error = only_error(text);
    CHECK(error.key == "view.stream");
    CHECK(error.where == where("ugvwatch.toml", line_of(text, "stream")));
    CHECK(error.message.find("loopback only") != std::string::npos);
    CHECK(error.message.find("SSH tunnel") != std::string::npos);
  }
  CHECK(only_error("[view]\nstream = \"127.0.0.1\"\n").key == "view.stream");  // no port
  CHECK(only_error("[view]\nstream = \"0.0.0.0:5610\"\n").message.find("unspecified address") !=
        std::string::npos);
  CHECK(only_error("[view]\nimage_hz = 31\n").key == "view.image_hz");
  CHECK(only_error("[view]\nimage_width = 10\n").key == "view.image_width");
  CHECK(only_error("[veiw]\nstream = \"127.0.0.1:5610\"\n").message.find("view") != std::string::npos);
}

TEST_CASE("config: a change under [view] reopens the debug stream, as an output", "[config][view]") {
  Config running;
  Config next = running;
  next.view.stream = "127.0.0.1:5610";
  const auto changes = compare_configs(running, next);
  REQUIRE(changes.changes.size() == 1);
  CHECK(changes.changes[0].key == "view.stream");
  CHECK(changes.changes[0].scope == ReloadScope::output);
}

TEST_CASE("config: the loopback is 127.0.0.0/8 and ::1, written any way", "[config][view]") {
  CHECK(is_loopback({"127.0.0.1", 1, HostKind::ipv4}));
  CHECK(is_loopback({"127.255.255.254", 1, HostKind::ipv4}));
  CHECK(is_loopback({"0:0:0:0:0:0:0:1", 1, HostKind::ipv6}));
  CHECK_FALSE(is_loopback({"128.0.0.1", 1, HostKind::ipv4}));
  CHECK_FALSE(is_loopback({"::", 1, HostKind::ipv6}));
  CHECK_FALSE(is_loopback({"::ffff:10.0.0.1", 1, HostKind::ipv6}));
  CHECK_FALSE(is_loopback({"localhost", 1, HostKind::name}));  // a name may resolve anywhere
}
