#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <limits>
#include <thread>
#include <vector>

#include "replay_test_support.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch::replay;
using namespace ugvwatch::replay::testing;

namespace {

struct StoredLaser {
  LaserEventType type;
  std::int64_t host_ns;
  std::vector<std::byte> bytes;
};

struct StoredFrame {
  FrameHeader header;
  std::vector<std::byte> pixels;
};

std::vector<StoredLaser> sample_laser_events() {
  std::vector<std::byte> every_byte_value(256);
  for (std::size_t i = 0; i < every_byte_value.size(); ++i) every_byte_value[i] = static_cast<std::byte>(i);
  return {
      {LaserEventType::connected, 1000, bytes_of("tcp://127.0.0.1:10940")},
      {LaserEventType::sent, 1001, bytes_of("BM\n")},
      {LaserEventType::received, 1002, bytes_of("BM\n00P\n\n")},
      {LaserEventType::received, 1003, every_byte_value},
      {LaserEventType::received, 1004, {}},
      {LaserEventType::received, 1005, pattern_bytes(3 * 1024 * 1024 + 17, 1)},
      {LaserEventType::sent, std::numeric_limits<std::int64_t>::max(), {}},
      {LaserEventType::received, -5, bytes_of("clock stepped back")},
      {LaserEventType::disconnected, 1006, bytes_of("connection reset by peer")},
  };
}

std::vector<StoredFrame> sample_frames() {
  return {
      {{.sequence = 0,
        .exposure_ns = 500,
        .received_ns = 540,
        .width = 4,
        .height = 3,
        .format = PixelFormat::mono8,
        .stride = 4},
       pattern_bytes(12, 2)},
      {{.sequence = 1,
        .exposure_ns = 1500,
        .received_ns = 1540,
        .width = 640,
        .height = 480,
        .format = PixelFormat::rgb24,
        .stride = 1924},
       pattern_bytes(1924 * 480, 3)},
      {{.sequence = 7,
        .exposure_ns = 2500,
        .received_ns = 2540,
        .width = 5,
        .height = 2,
        .format = PixelFormat::mono16,
        .stride = 12},
       pattern_bytes(24, 4)},
      {{.sequence = 8,
        .exposure_ns = 3500,
        .received_ns = 3540,
        .width = 6,
        .height = 2,
        .format = PixelFormat::yuyv,
        .stride = 12},
       pattern_bytes(24, 5)},
      {{.sequence = 9,
        .exposure_ns = 4500,
        .received_ns = 4540,
        .width = 8,
        .height = 8,
        .format = PixelFormat::bayer_rggb8,
        .stride = 8},
       pattern_bytes(64, 6)},
  };
}

}  // namespace

TEST_CASE("replay: every laser event and frame written is read back identical", "[replay][roundtrip]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  const Manifest manifest{.created_ns = 1765700000000000000,
                          .node = "ugv1",
                          .sources = {{"laser", "tcp://192.168.0.10:10940"}, {"camera", "dc1394 guid 0x1"}}};
  const auto laser = sample_laser_events();
  const auto frames = sample_frames();

  std::uint64_t expected_laser_size = 16;
  std::uint64_t expected_camera_size = 16;
  {
    auto writer = RecordingWriter::create(dir, manifest);
    REQUIRE(writer.ok());
    for (const auto& e : laser) {
      REQUIRE(writer->append_laser(e.type, e.host_ns, e.bytes).ok());
      expected_laser_size += 24 + e.bytes.size();
    }
    for (const auto& f : frames) {
      REQUIRE(writer->append_frame(f.header, f.pixels).ok());
      expected_camera_size += 24 + 32 + f.pixels.size();
    }
    REQUIRE(writer->flush().ok());
    CHECK(writer->laser_counters().records_written == laser.size());
    CHECK(writer->laser_counters().records_dropped == 0);
    CHECK(writer->laser_counters().bytes_written == expected_laser_size);
    CHECK(writer->camera_counters().records_written == frames.size());
    CHECK(writer->camera_counters().bytes_written == expected_camera_size);
    REQUIRE(writer->close().ok());
  }
  CHECK(std::filesystem::file_size(dir / "laser.rec") == expected_laser_size);
  CHECK(std::filesystem::file_size(dir / "camera.rec") == expected_camera_size);

  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  CHECK(reader->manifest().format_version == 1);
  CHECK(reader->manifest().created_ns == manifest.created_ns);
  CHECK(reader->manifest().node == manifest.node);
  CHECK(reader->manifest().sources == manifest.sources);
  REQUIRE(reader->has_laser());
  REQUIRE(reader->has_camera());

  for (const auto& expected : laser) {
    const auto event = reader->next_laser();
    REQUIRE(event.has_value());
    CHECK(event->type == expected.type);
    CHECK(event->host_ns == expected.host_ns);
    CHECK(same_bytes(event->bytes, expected.bytes));
  }
  CHECK_FALSE(reader->next_laser().has_value());

  for (const auto& expected : frames) {
    const auto frame = reader->next_frame();
    REQUIRE(frame.has_value());
    CHECK(frame->header == expected.header);
    CHECK(same_bytes(frame->pixels, expected.pixels));
  }
  CHECK_FALSE(reader->next_frame().has_value());
  CHECK(reader->issues().empty());
  CHECK(reader->laser_records_read() == laser.size());
  CHECK(reader->camera_records_read() == frames.size());
}

TEST_CASE("replay: a stream that was not recorded is absent and reads as empty", "[replay][roundtrip]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  {
    auto writer = RecordingWriter::create(dir, test_manifest(), streams(false, true));
    REQUIRE(writer.ok());
    CHECK(writer->manifest().created_ns > 0);  // stamped at creation when not given
    const auto refused = writer->append_laser(LaserEventType::received, 1, bytes_of("x"));
    REQUIRE_FALSE(refused.ok());
    CHECK_THAT(refused.error().message, Catch::Matchers::Contains("no laser stream"));
    const auto frame = sample_frames().front();
    REQUIRE(writer->append_frame(frame.header, frame.pixels).ok());
  }
  CHECK_FALSE(std::filesystem::exists(dir / "laser.rec"));
  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  CHECK_FALSE(reader->has_laser());
  CHECK_FALSE(reader->next_laser().has_value());
  const auto event = reader->next_event();
  REQUIRE(event.has_value());
  REQUIRE(std::holds_alternative<CameraFrame>(*event));
  CHECK(std::get<CameraFrame>(*event).header == sample_frames().front().header);
  CHECK_FALSE(reader->next_event().has_value());
}

TEST_CASE("replay: an empty stream (header only) reads as no records and no issues", "[replay][roundtrip]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  REQUIRE(RecordingWriter::create(dir, test_manifest()).ok());
  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  CHECK(reader->has_laser());
  CHECK(reader->has_camera());
  CHECK_FALSE(reader->next_event().has_value());
  CHECK(reader->issues().empty());
}

TEST_CASE("replay: laser and camera appends from two threads both arrive intact", "[replay][roundtrip]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  constexpr std::uint64_t kRecords = 200;
  {
    // A zero sync interval syncs after every record: the slowest, safest setting.
    auto writer =
        RecordingWriter::create(dir, test_manifest(), streams(true, true, std::chrono::nanoseconds(0)));
    REQUIRE(writer.ok());
    std::atomic<int> failures{0};
    std::thread laser_thread([&] {
      for (std::uint64_t i = 0; i < kRecords; ++i) {
        if (!writer
                 ->append_laser(LaserEventType::received, static_cast<std::int64_t>(2 * i),
                                pattern_bytes(64, i))
                 .ok()) {
          ++failures;
        }
      }
    });
    std::thread camera_thread([&] {
      for (std::uint64_t i = 0; i < kRecords; ++i) {
        const FrameHeader header{.sequence = i,
                                 .exposure_ns = static_cast<std::int64_t>(2 * i),
                                 .received_ns = static_cast<std::int64_t>(2 * i + 1),
                                 .width = 8,
                                 .height = 2,
                                 .format = PixelFormat::mono8,
                                 .stride = 8};
        if (!writer->append_frame(header, pattern_bytes(16, 1000 + i)).ok()) ++failures;
      }
    });
    laser_thread.join();
    camera_thread.join();
    CHECK(failures == 0);
    REQUIRE(writer->close().ok());
  }
  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  for (std::uint64_t k = 0; k < 2 * kRecords; ++k) {
    INFO("event " << k);
    const auto event = reader->next_event();
    REQUIRE(event.has_value());
    CHECK(host_ns(*event) == static_cast<std::int64_t>(k));  // alternating laser (even) and camera (odd)
    const std::uint64_t i = k / 2;
    if (k % 2 == 0) {
      REQUIRE(std::holds_alternative<LaserEvent>(*event));
      CHECK(same_bytes(std::get<LaserEvent>(*event).bytes, pattern_bytes(64, i)));
    } else {
      REQUIRE(std::holds_alternative<CameraFrame>(*event));
      CHECK(std::get<CameraFrame>(*event).header.sequence == i);
      CHECK(same_bytes(std::get<CameraFrame>(*event).pixels, pattern_bytes(16, 1000 + i)));
    }
  }
  CHECK_FALSE(reader->next_event().has_value());
  CHECK(reader->issues().empty());
}
