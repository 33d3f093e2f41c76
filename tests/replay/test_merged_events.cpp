#include <algorithm>
#include <catch2/catch.hpp>
#include <tuple>
#include <vector>

#include "replay_test_support.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch::replay;
using namespace ugvwatch::replay::testing;

namespace {

enum Source { laser = 0, camera = 1 };  // the order breaks timestamp ties: laser first

struct Expected {
  std::int64_t ns;
  Source source;
  std::uint64_t index;  // position within its own stream
};

void write(const std::filesystem::path& dir, const std::vector<std::int64_t>& laser_ns,
           const std::vector<std::int64_t>& camera_ns) {
  auto writer = RecordingWriter::create(dir, test_manifest());
  REQUIRE(writer.ok());
  for (std::size_t i = 0; i < laser_ns.size(); ++i) {
    REQUIRE(writer->append_laser(LaserEventType::received, laser_ns[i], bytes_of(std::to_string(i))).ok());
  }
  for (std::size_t i = 0; i < camera_ns.size(); ++i) {
    const FrameHeader header{.sequence = i,
                             .exposure_ns = camera_ns[i] - 3,  // ordering is by arrival, not exposure
                             .received_ns = camera_ns[i],
                             .width = 1,
                             .height = 1,
                             .format = PixelFormat::mono8,
                             .stride = 1};
    REQUIRE(writer->append_frame(header, std::vector<std::byte>(1)).ok());
  }
}

std::vector<Expected> expected_order(const std::vector<std::int64_t>& laser_ns,
                                     const std::vector<std::int64_t>& camera_ns) {
  std::vector<Expected> all;
  for (std::size_t i = 0; i < laser_ns.size(); ++i) all.push_back({laser_ns[i], laser, i});
  for (std::size_t i = 0; i < camera_ns.size(); ++i) all.push_back({camera_ns[i], camera, i});
  std::stable_sort(all.begin(), all.end(), [](const Expected& a, const Expected& b) {
    return std::tie(a.ns, a.source) < std::tie(b.ns, b.source);
  });
  return all;
}

void check_merged(RecordingReader& reader, const std::vector<Expected>& expected) {
  for (std::size_t k = 0; k < expected.size(); ++k) {
    INFO("event " << k);
    const auto event = reader.next_event();
    REQUIRE(event.has_value());
    CHECK(host_ns(*event) == expected[k].ns);
    if (expected[k].source == laser) {
      REQUIRE(std::holds_alternative<LaserEvent>(*event));
      CHECK(text_of(std::get<LaserEvent>(*event).bytes) == std::to_string(expected[k].index));
    } else {
      REQUIRE(std::holds_alternative<CameraFrame>(*event));
      CHECK(std::get<CameraFrame>(*event).header.sequence == expected[k].index);
    }
  }
  CHECK_FALSE(reader.next_event().has_value());
}

}  // namespace

TEST_CASE("replay: merged events come in timestamp order, laser first on ties", "[replay][merge]") {
  TempDir scratch;
  const std::vector<std::int64_t> laser_ns = {10, 20, 20, 35, 50, 50, 70};
  const std::vector<std::int64_t> camera_ns = {5, 20, 30, 50, 60, 80, 90};
  write(scratch / "rec", laser_ns, camera_ns);
  auto reader = RecordingReader::open(scratch / "rec");
  REQUIRE(reader.ok());
  check_merged(*reader, expected_order(laser_ns, camera_ns));
}

TEST_CASE("replay: merging many pseudo-random timestamps matches a stable sort", "[replay][merge]") {
  TempDir scratch;
  std::vector<std::int64_t> laser_ns;
  std::vector<std::int64_t> camera_ns;
  const auto steps = pattern_bytes(2000, 42);
  std::int64_t t_laser = 0;
  std::int64_t t_camera = 0;
  for (std::size_t i = 0; i < 1000; ++i) {
    t_laser += std::to_integer<int>(steps[i]) % 4;  // steps of 0..3 ns give plenty of ties
    t_camera += std::to_integer<int>(steps[1000 + i]) % 7;
    laser_ns.push_back(t_laser);
    if (i % 2 == 0) camera_ns.push_back(t_camera);
  }
  write(scratch / "rec", laser_ns, camera_ns);
  auto reader = RecordingReader::open(scratch / "rec");
  REQUIRE(reader.ok());
  check_merged(*reader, expected_order(laser_ns, camera_ns));
}

TEST_CASE("replay: per-stream reads and merged reads share one lookahead", "[replay][merge]") {
  TempDir scratch;
  write(scratch / "rec", {1, 2, 3}, {2});
  auto reader = RecordingReader::open(scratch / "rec");
  REQUIRE(reader.ok());
  const auto first = reader->next_event();  // laser 0 (t=1); camera 0 waits in the lookahead
  REQUIRE(first.has_value());
  CHECK(std::holds_alternative<LaserEvent>(*first));
  const auto frame = reader->next_frame();  // the frame held in the lookahead, not a later one
  REQUIRE(frame.has_value());
  CHECK(frame->header.sequence == 0);
  std::vector<std::int64_t> rest;
  while (auto event = reader->next_event()) rest.push_back(host_ns(*event));
  CHECK(rest == std::vector<std::int64_t>{2, 3});
}
