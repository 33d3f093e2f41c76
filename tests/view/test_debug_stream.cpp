// The daemon's debug stream (docs/view.md, "A running daemon") over real UDP on the loopback: the
// page's messages, one datagram each, and the viewer's check of what it relays.
//
// Cost: well under a second (a few hundred loopback datagrams and a dozen JPEG encodings).
#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "base64_decode.hpp"
#include "support/debug_stream_collector.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/view/debug_stream.hpp"
#include "ugvwatch/view/stream_relay.hpp"

namespace {
using namespace std::chrono_literals;
using nlohmann::json;
namespace view = ugvwatch::view;

view::DebugStreamOptions options_for(std::uint16_t port, double image_hz) {
  view::DebugStreamOptions o;
  o.destination = ugvwatch::config::parse_udp_destination("127.0.0.1:" + std::to_string(port)).value();
  o.image_hz = image_hz;
  o.zone = {0, 10, -5, 5};
  return o;
}

// `readings` valid readings at 0.25° steps, 5 m away.
ugvwatch::Scan scan_of(std::size_t readings) {
  ugvwatch::Scan scan;
  scan.seq = 9;
  scan.host_ns = 1'765'700'000'000'000'000;
  scan.geometry.angle_increment_rad = std::numbers::pi / 720.0;
  scan.geometry.angle_of_step0_rad = -std::numbers::pi / 2;
  scan.geometry.min_range_mm = 23;
  scan.geometry.max_range_mm = 60000;
  scan.ranges_mm.assign(readings, 5000);
  return scan;
}

// A 752 x 480 gradient: something for the JPEG encoder to keep.
ugvwatch::Frame gradient_frame(std::uint64_t seq) {
  ugvwatch::Frame f;
  f.seq = seq;
  f.width = 752;
  f.height = 480;
  f.stride = 752;
  f.pixels.resize(752u * 480u);
  for (std::size_t i = 0; i < f.pixels.size(); ++i) f.pixels[i] = static_cast<std::uint8_t>(i % 752 / 3);
  return f;
}

}  // namespace

TEST_CASE("debug stream: every cycle is one datagram, the page's cycle message of a live stream",
          "[view][stream]") {
  ugvwatch::testing::DebugStreamCollector receiver;
  auto stream = view::DebugStream::open(options_for(receiver.port(), 0)).value();
  const auto scan = scan_of(1081);
  ugvwatch::pipeline::CycleResult cycle;
  cycle.scan = &scan;
  ugvwatch::output::DetectionMessage detection;
  std::vector<std::string> expected;
  for (std::uint64_t i = 0; i < 50; ++i) {
    cycle.scan_seq = i;
    cycle.stamp_ns = scan.host_ns + static_cast<std::int64_t>(i) * 25'000'000;
    stream->publish({cycle, detection, i % 2 ? std::optional<std::uint64_t>(100 + i) : std::nullopt, false});
    std::string text;
    view::cycle_message({cycle,
                         detection,
                         i % 2 ? std::optional<std::uint64_t>(100 + i) : std::nullopt,
                         false,
                         {0, 10, -5, 5},
                         std::nullopt},
                        text);
    expected.push_back(text);
  }
  const auto got = receiver.take(300ms);
  CHECK(got == expected);  // in order, whole, nothing else (no frames: no images)
  const auto first = json::parse(got.at(1));
  CHECK(first["replay"].is_null());  // a live stream: the page shows no replay controls
  CHECK(first["seq"] == 101);
  CHECK(first["points"].size() == 2 * 1081);
  const auto s = stream->stats();
  CHECK(s.cycles_sent == 50);
  CHECK(s.images_sent == 0);
  CHECK(s.too_large == 0);
}

TEST_CASE("debug stream: camera images at most image_hz, scaled to image_width, skipped while one is encoded",
          "[view][stream]") {
  ugvwatch::testing::DebugStreamCollector receiver;
  auto options = options_for(receiver.port(), 10);
  options.image.max_width = 200;
  auto stream = view::DebugStream::open(options).value();
  const auto scan = scan_of(100);
  ugvwatch::pipeline::CycleResult cycle;
  cycle.scan = &scan;
  ugvwatch::output::DetectionMessage detection;
  const auto start = ugvwatch::monotonic_ns();
  for (std::uint64_t i = 0; i < 40; ++i) {
    const auto frame = gradient_frame(i / 2);  // two scans to a frame, as 40 Hz meets 20 fps
    cycle.frame = &frame;
    stream->publish({cycle, detection, std::nullopt, false});
    std::this_thread::sleep_for(10ms);
  }
  const auto elapsed_ns = ugvwatch::monotonic_ns() - start;
  const auto got = receiver.take(500ms);
  std::size_t cycles = 0;
  std::vector<json> images;
  for (const auto& text : got) {
    const auto kind = view::stream_message_kind(text);
    REQUIRE(kind);
    if (*kind == view::MessageKind::cycle) {
      ++cycles;
    } else {
      images.push_back(json::parse(text));
    }
  }
  CHECK(cycles == 40);
  // The first frame goes at once; then one per 100 ms at most.
  REQUIRE_FALSE(images.empty());
  CHECK(images.size() <= 1 + static_cast<std::size_t>(elapsed_ns / 100'000'000));
  const auto s = stream->stats();
  CHECK(s.images_sent == images.size());
  for (std::size_t i = 1; i < images.size(); ++i)
    CHECK(images[i]["frame_seq"].get<std::uint64_t>() > images[i - 1]["frame_seq"].get<std::uint64_t>());
  // The frame's own size (the regions are in it), the picture scaled down.
  CHECK(images[0]["frame_seq"] == 0);
  CHECK(images[0]["width"] == 752);
  CHECK(images[0]["height"] == 480);
  const cv::Mat picture = cv::imdecode(ugvwatch::testing::base64_decode(images[0]["jpeg"].get<std::string>()),
                                       cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(picture.empty());
  CHECK(picture.cols == 200);  // image_width
  CHECK(picture.rows == 127);  // 480 scaled as 752 to 200
}

TEST_CASE("debug stream: a cycle too large for a datagram is counted, not sent, and the stream goes on",
          "[view][stream]") {
  ugvwatch::testing::DebugStreamCollector receiver;
  auto stream = view::DebugStream::open(options_for(receiver.port(), 0)).value();
  ugvwatch::output::DetectionMessage detection;
  const auto huge = scan_of(8000);  // 8000 points of about 11 characters: past 65507 bytes
  const auto small = scan_of(10);
  ugvwatch::pipeline::CycleResult cycle;
  cycle.scan = &huge;
  stream->publish({cycle, detection, std::nullopt, false});
  cycle.scan = &small;
  stream->publish({cycle, detection, std::nullopt, false});
  const auto got = receiver.take(300ms);
  REQUIRE(got.size() == 1);
  CHECK(json::parse(got[0])["points"].size() == 20);
  CHECK(stream->stats().too_large == 1);
  CHECK(stream->stats().cycles_sent == 1);
}

TEST_CASE("debug stream: with no viewer listening, publishing neither waits nor fails", "[view][stream]") {
  std::uint16_t closed_port = 0;
  {
    ugvwatch::testing::DebugStreamCollector receiver;
    closed_port = receiver.port();
  }
  auto stream = view::DebugStream::open(options_for(closed_port, 30)).value();
  const auto scan = scan_of(1081);
  ugvwatch::pipeline::CycleResult cycle;
  cycle.scan = &scan;
  ugvwatch::output::DetectionMessage detection;
  for (std::uint64_t i = 0; i < 200; ++i) {
    const auto frame = gradient_frame(i);
    cycle.frame = &frame;
    stream->publish({cycle, detection, std::nullopt, false});
  }
  // The kernel reports the closed port back (ICMP), and that is all: counted.
  std::this_thread::sleep_for(50ms);
  cycle.frame = nullptr;  // the loop's frames are gone
  stream->publish({cycle, detection, std::nullopt, false});
  const auto s = stream->stats();
  CHECK(s.send_errors > 0);
  CHECK(s.cycles_sent + s.send_errors >= 200);
}

TEST_CASE("viewer relays the daemon's messages only: whole JSON with a cycle or image type first",
          "[view][stream]") {
  CHECK(view::stream_message_kind(R"({"type":"cycle","seq":null,"points":[]})") == view::MessageKind::cycle);
  CHECK(view::stream_message_kind(R"({"type":"image","frame_seq":1,"jpeg":""})") == view::MessageKind::image);
  CHECK_FALSE(view::stream_message_kind(R"({"type":"cycle","seq":)"));          // cut
  CHECK_FALSE(view::stream_message_kind(R"({"type":"heartbeat","seq":3})"));    // not a page message
  CHECK_FALSE(view::stream_message_kind(R"({"seq":3,"type":"cycle","x":1})"));  // not as the daemon writes it
  CHECK_FALSE(view::stream_message_kind(R"({"type":"cycle",} garbage)"));
  CHECK_FALSE(view::stream_message_kind(""));
  CHECK_FALSE(view::stream_message_kind("\x01\x02\x03"));
}
