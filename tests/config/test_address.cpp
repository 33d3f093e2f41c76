#include "test_support.hpp"
#include "ugvwatch/config/address.hpp"

using namespace ugvwatch::config;

TEST_CASE("config: laser address: IPv4, bracketed IPv6, host name", "[config]") {
  const auto v4 = parse_laser_address("tcp://192.168.0.10:10940");
  REQUIRE(v4.ok());
  CHECK(v4.value().endpoint == HostPort{"192.168.0.10", 10940, HostKind::ipv4});

  const auto v6 = parse_laser_address("tcp://[::1]:10940");
  REQUIRE(v6.ok());
  CHECK(v6.value().endpoint == HostPort{"::1", 10940, HostKind::ipv6});
  CHECK(v6.value().to_string() == "tcp://[::1]:10940");

  const auto zoned = parse_laser_address("tcp://[fe80::1%eth0]:10940");
  REQUIRE(zoned.ok());
  CHECK(zoned.value().endpoint.host == "fe80::1%eth0");

  const auto name = parse_laser_address("tcp://hokuyo-front.local:10940");
  REQUIRE(name.ok());
  CHECK(name.value().endpoint == HostPort{"hokuyo-front.local", 10940, HostKind::name});
}

TEST_CASE("config: laser address errors say what is wrong", "[config]") {
  const auto message = [](std::string_view text) {
    const auto result = parse_laser_address(text);
    REQUIRE_FALSE(result.ok());
    return result.errors().front().message;
  };
  CHECK(message("tcp://[::1:10940") == "\"tcp://[::1:10940\" has an unclosed '[' (expected tcp://HOST:PORT)");
  CHECK(message("tcp://[::1]") == "\"tcp://[::1]\" has no port (expected tcp://HOST:PORT)");
  CHECK(message("tcp://:10940") == "\"tcp://:10940\" has no host (expected tcp://HOST:PORT)");
  CHECK(message("tcp://10.0.0.1:70000") ==
        "\"tcp://10.0.0.1:70000\": port \"70000\" is not a number from 1 to 65535");
  CHECK(message("tcp://10.0.0.1:10940/") ==
        "\"tcp://10.0.0.1:10940/\": port \"10940/\" is not a number from 1 to 65535");
  CHECK(message("tcp://under_score:10940") == "\"under_score\" is not a valid host name");
  CHECK(message("tcp://0.0.0.0:10940") ==
        "\"tcp://0.0.0.0:10940\": the unspecified address 0.0.0.0 cannot be connected to");
  CHECK(message("") ==
        "\"\" does not start with \"tcp://\" or \"serial://\" (expected tcp://HOST:PORT or "
        "serial:///dev/DEVICE)");
}

TEST_CASE("config: laser address: a serial device, kept as written", "[config]") {
  const auto acm = parse_laser_address("serial:///dev/ttyACM0");
  REQUIRE(acm.ok());
  CHECK(acm.value().transport == LaserTransport::serial);
  CHECK(acm.value().device == "/dev/ttyACM0");
  CHECK(acm.value().to_string() == "serial:///dev/ttyACM0");

  // A stable name is not resolved here: the driver follows it on every open.
  const auto by_id = parse_laser_address("serial:///dev/serial/by-id/usb-Hokuyo_Data_Flex_for_USB-if00");
  REQUIRE(by_id.ok());
  CHECK(by_id.value().device == "/dev/serial/by-id/usb-Hokuyo_Data_Flex_for_USB-if00");

  CHECK(parse_laser_address("tcp://192.168.0.10:10940").value().transport == LaserTransport::tcp);
}

TEST_CASE("config: serial laser address errors", "[config]") {
  const auto message = [](std::string_view text) {
    const auto result = parse_laser_address(text);
    REQUIRE_FALSE(result.ok());
    return result.errors().front().message;
  };
  CHECK(message("serial://") == "\"serial://\" has no device path (expected serial:///dev/DEVICE)");
  CHECK(message("serial://ttyACM0") ==
        "\"serial://ttyACM0\": the device path must be absolute, e.g. serial:///dev/ttyACM0");
  CHECK(message("serial:///dev/") == "\"serial:///dev/\": the device path names a directory, not a device");
  CHECK(message("/dev/ttyACM0") == "\"/dev/ttyACM0\": a serial device is written serial:///dev/ttyACM0");
}

TEST_CASE("config: UDP destinations are classified", "[config]") {
  const auto delivery = [](std::string_view text) {
    const auto result = parse_udp_destination(text);
    INFO(text << ": " << result.error_text());
    REQUIRE(result.ok());
    return result.value().delivery;
  };
  CHECK(delivery("127.0.0.1:5600") == Delivery::unicast);
  CHECK(delivery("192.168.0.255:5600") == Delivery::unicast);  // directed broadcast: depends on the netmask
  CHECK(delivery("255.255.255.255:5600") == Delivery::broadcast);
  CHECK(delivery("224.0.0.1:5600") == Delivery::multicast);
  CHECK(delivery("239.255.0.1:5600") == Delivery::multicast);
  CHECK(delivery("240.0.0.1:5600") == Delivery::unicast);
  CHECK(delivery("[::1]:5600") == Delivery::unicast);
  CHECK(delivery("[ff02::1%eth0]:5600") == Delivery::multicast);
  CHECK(delivery("[ff15::abcd]:5600") == Delivery::multicast);
  CHECK(delivery("base-station:5600") == Delivery::unicast);

  const auto v6 = parse_udp_destination("[2001:db8::7]:5600");
  REQUIRE(v6.ok());
  CHECK(v6.value().endpoint == HostPort{"2001:db8::7", 5600, HostKind::ipv6});
  CHECK(v6.value().to_string() == "[2001:db8::7]:5600");
}

TEST_CASE("config: UDP destination errors", "[config]") {
  const auto message = [](std::string_view text) {
    const auto result = parse_udp_destination(text);
    REQUIRE_FALSE(result.ok());
    return result.errors().front().message;
  };
  CHECK(message("::1:5600") == "\"::1:5600\": an IPv6 address must be written in brackets, e.g. [::1]:5600");
  CHECK(message("[ff02::1%]:5600") == "\"ff02::1%\" has an invalid zone (interface) after '%'");
  CHECK(message("1.2.3:5600") == "\"1.2.3\" is not a valid IPv4 address");
  CHECK(message("-bad-.example:5600") == "\"-bad-.example\" is not a valid host name");
  CHECK(message("[::]:5600") == "\"[::]:5600\": the unspecified address [::] cannot be connected to");
  CHECK(message("host:+5600") == "\"host:+5600\": port \"+5600\" is not a number from 1 to 65535");
}
