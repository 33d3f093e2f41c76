// The synchronizer's waiting policy on crafted stamp sequences; time is passed in, so these
// are exact and involve no sleeping.
#include <catch2/catch.hpp>

#include "ugvwatch/pipeline/scan_frame_synchronizer.hpp"

using namespace ugvwatch;
using pipeline::ScanFrameSynchronizer;
using pipeline::SyncOptions;

namespace {
constexpr std::int64_t ms = 1'000'000;

Scan scan_at(std::int64_t stamp, std::uint64_t seq) {
  Scan s;
  s.seq = seq;
  s.host_ns = stamp;
  s.ranges_mm.assign(4, 1000);
  return s;
}
Frame frame_at(std::int64_t stamp, std::uint64_t seq) {
  Frame f;
  f.seq = seq;
  f.host_ns = stamp;
  f.width = 2;
  f.height = 1;
  f.stride = 2;
  f.pixels = {1, 2};
  return f;
}
SyncOptions options() {
  SyncOptions o;
  o.tolerance_ns = 8 * ms;
  o.max_wait_ns = 20 * ms;
  o.max_frames = 8;
  return o;
}
}  // namespace

TEST_CASE("sync: a frame stamped after the scan settles it: no later frame can be nearer", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  for (auto [t, seq] : {std::pair{990 * ms, 1}, {1007 * ms, 2}}) {
    auto f = frame_at(t, seq);
    sync.push_frame(f);
  }
  auto s = scan_at(1000 * ms, 10);
  sync.push_scan(s, 1025 * ms);
  // 1007 is nearest (7 ms, against 10 ms for 990); frames come in stamp order, so nothing nearer
  // can follow it.
  const auto pair = sync.ready(1025 * ms);
  REQUIRE(pair);
  CHECK(pair->scan->seq == 10);
  REQUIRE(pair->frame != nullptr);
  CHECK(pair->frame->seq == 2);
  sync.release_head();
  CHECK(sync.counters().paired == 1);
  CHECK(sync.counters().waited_out == 0);
}

TEST_CASE("sync: a scan waits while the next frame, a frame interval on, could still be nearer", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  // 30 fps: frames 33 ms apart.
  for (auto [t, seq] : {std::pair{934 * ms, 1}, {967 * ms, 2}}) {
    auto f = frame_at(t, seq);
    sync.push_frame(f);
  }
  auto s = scan_at(985 * ms, 10);  // 18 ms after 967; the next frame, at 1000 or later, may be 15 ms away
  sync.push_scan(s, 1010 * ms);
  CHECK_FALSE(sync.ready(1011 * ms));
  auto next = frame_at(1000 * ms, 3);
  sync.push_frame(next);
  const auto pair = sync.ready(1012 * ms);
  REQUIRE(pair);
  CHECK(pair->frame == nullptr);  // 15 ms: outside the 8 ms tolerance, so laser only
  sync.release_head();
  CHECK(sync.counters().laser_only == 1);
  CHECK(sync.counters().waited_out == 0);
}

TEST_CASE("sync: a frame just before the scan settles it when the next one would be farther", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  for (auto [t, seq] : {std::pair{934 * ms, 1}, {967 * ms, 2}}) {
    auto f = frame_at(t, seq);
    sync.push_frame(f);
  }
  // 5 ms after 967: the next frame comes 33 ms after 967 at the earliest, 28 ms after the scan.
  auto s = scan_at(972 * ms, 10);
  sync.push_scan(s, 997 * ms);
  const auto pair = sync.ready(997 * ms);
  REQUIRE(pair);
  REQUIRE(pair->frame != nullptr);
  CHECK(pair->frame->seq == 2);
  sync.release_head();
  // Exactly half an interval after the newest frame is still settled (the earlier frame wins a tie).
  auto tie = scan_at(967 * ms + 33 * ms / 2, 11);
  sync.push_scan(tie, 1009 * ms);
  CHECK(sync.ready(1009 * ms));
}

TEST_CASE("sync: without a known frame interval a scan after the newest frame waits", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  auto only = frame_at(998 * ms, 1);
  sync.push_frame(only);
  auto s = scan_at(1000 * ms, 10);
  sync.push_scan(s, 1025 * ms);
  CHECK_FALSE(sync.ready(1026 * ms));  // one frame: the camera's rate is not known yet
  auto later = frame_at(1004 * ms, 2);
  sync.push_frame(later);
  const auto pair = sync.ready(1027 * ms);
  REQUIRE(pair);
  CHECK(pair->frame->seq == 1);  // 2 ms against 4 ms
}

TEST_CASE("sync: no frame within tolerance gives a laser-only scan after the wait", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  auto f = frame_at(970 * ms, 1);  // 30 ms away: outside the 8 ms tolerance
  sync.push_frame(f);
  auto s = scan_at(1000 * ms, 1);
  sync.push_scan(s, 1025 * ms);
  CHECK_FALSE(sync.ready(1044 * ms));  // 19 ms waited
  const auto pair = sync.ready(1045 * ms);  // 20 ms: max_wait reached
  REQUIRE(pair);
  CHECK(pair->frame == nullptr);
  sync.release_head();
  CHECK(sync.counters().laser_only == 1);
  CHECK(sync.counters().waited_out == 1);
}

TEST_CASE("sync: a camera that is not live never delays a scan", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(false);
  auto s = scan_at(1000 * ms, 1);
  sync.push_scan(s, 1025 * ms);
  const auto pair = sync.ready(1025 * ms);
  REQUIRE(pair);
  CHECK(pair->frame == nullptr);
}

TEST_CASE("sync: scans are released in order even when a later one is settled first", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  auto s1 = scan_at(1000 * ms, 1);
  auto s2 = scan_at(1025 * ms, 2);
  sync.push_scan(s1, 1025 * ms);
  sync.push_scan(s2, 1050 * ms);
  for (std::int64_t t = 1003, seq = 1; t <= 1053; t += 17, ++seq) {
    auto f = frame_at(t * ms, static_cast<std::uint64_t>(seq));
    sync.push_frame(f);
  }
  auto first = sync.ready(1051 * ms);
  REQUIRE(first);
  CHECK(first->scan->seq == 1);
  CHECK(first->frame->host_ns == 1003 * ms);
  sync.release_head();
  auto second = sync.ready(1051 * ms);
  REQUIRE(second);
  CHECK(second->scan->seq == 2);
  CHECK(second->frame->host_ns == 1020 * ms);
}

TEST_CASE("sync: a fast camera's surplus frames are discarded and counted", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.set_camera_live(true);
  for (int k = 0; k < 20; ++k) {  // 200 fps for 100 ms, more than max_frames
    auto f = frame_at((900 + 5 * k) * ms, static_cast<std::uint64_t>(k));
    sync.push_frame(f);
  }
  CHECK(sync.buffered_frames() == 8);
  CHECK(sync.counters().frames_overflow == 12);
  auto s = scan_at(990 * ms, 1);
  sync.push_scan(s, 1015 * ms);
  const auto pair = sync.ready(1015 * ms);  // the newest frame (995) is after the scan: settled
  REQUIRE(pair);
  CHECK(pair->frame->host_ns == 990 * ms);
}

TEST_CASE("sync: contents are swapped, not copied, and storage is recycled", "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  auto s = scan_at(1000 * ms, 1);
  const auto* data = s.ranges_mm.data();
  sync.push_scan(s, 1000 * ms);
  CHECK(s.ranges_mm.empty());
  auto pair = sync.ready(1000 * ms);
  REQUIRE(pair);
  CHECK(pair->scan->ranges_mm.data() == data);
  sync.release_head();
  auto next = scan_at(1025 * ms, 2);
  sync.push_scan(next, 1025 * ms);
  // The recycled storage (the first scan's buffer) came back to the caller.
  CHECK(next.ranges_mm.data() == data);
}

TEST_CASE("sync: preallocated, every scan taken is paid with storage for a whole one, at any depth",
          "[pipeline][sync]") {
  ScanFrameSynchronizer sync(options());
  sync.preallocate_scans(16, 1081);
  // A backlog of 16 scans at once, deeper than any before: each slot gets back room for 1081.
  for (std::uint64_t i = 0; i < 16; ++i) {
    Scan slot = scan_at(static_cast<std::int64_t>(i) * 25 * ms, i);
    sync.push_scan(slot, 0);
    INFO("scan " << i);
    CHECK(slot.ranges_mm.capacity() >= 1081);
    CHECK(slot.intensities.capacity() >= 1081);
  }
  CHECK(sync.waiting_scans() == 16);
}
