// The sequence tracker on crafted streams: in order, gaps, late and duplicate datagrams, restarts.
#include <catch2/catch.hpp>

#include "ugvwatch/output/sequence_tracker.hpp"

using namespace ugvwatch::output;
using Kind = SequenceEvent::Kind;

namespace {

constexpr std::int64_t second = 1'000'000'000;

// Datagram `seq` of a sender that started at `start_ns` and sends one datagram every 25 ms.
std::int64_t sent_at(std::uint64_t seq, std::int64_t start_ns = 1000 * second) {
  return start_ns + static_cast<std::int64_t>(seq) * 25'000'000;
}

}  // namespace

TEST_CASE("output: an unbroken stream is first then next", "[output][sequence]") {
  SequenceTracker tracker;
  CHECK(tracker.observe("ugv1", "127.0.0.1:4000", 100, sent_at(100)).kind == Kind::first);
  for (std::uint64_t seq = 101; seq < 200; ++seq) {
    const auto event = tracker.observe("ugv1", "127.0.0.1:4000", seq, sent_at(seq));
    CHECK(event.kind == Kind::next);
    CHECK(event.previous == seq - 1);
  }
  const auto* c = tracker.counters("ugv1", "127.0.0.1:4000");
  REQUIRE(c != nullptr);
  CHECK(c->received == 100);
  CHECK(c->lost == 0);
}

TEST_CASE("output: a gap counts the missing datagrams, a late one fills it", "[output][sequence]") {
  SequenceTracker tracker;
  tracker.observe("ugv1", "a", 10, sent_at(10));
  const auto gap = tracker.observe("ugv1", "a", 14, sent_at(14));
  CHECK(gap.kind == Kind::gap);
  CHECK(gap.missing == 3);
  CHECK(gap.previous == 10);
  CHECK(tracker.counters("ugv1", "a")->lost == 3);

  const auto late = tracker.observe("ugv1", "a", 12, sent_at(12));
  CHECK(late.kind == Kind::late);
  CHECK(tracker.counters("ugv1", "a")->lost == 2);
  CHECK(tracker.counters("ugv1", "a")->late == 1);

  // The same late datagram again, and the newest again: duplicates.
  CHECK(tracker.observe("ugv1", "a", 12, sent_at(12)).kind == Kind::duplicate);
  CHECK(tracker.observe("ugv1", "a", 14, sent_at(14)).kind == Kind::duplicate);
  CHECK(tracker.observe("ugv1", "a", 10, sent_at(10)).kind == Kind::duplicate);
  CHECK(tracker.counters("ugv1", "a")->duplicates == 3);
  CHECK(tracker.observe("ugv1", "a", 15, sent_at(15)).kind == Kind::next);
}

TEST_CASE("output: a long gap still remembers what arrived", "[output][sequence]") {
  SequenceTracker tracker;
  tracker.observe("n", "s", 0, sent_at(0));
  CHECK(tracker.observe("n", "s", 1000, sent_at(1000)).missing == 999);
  // 999 was among the missing: it arrives late, and a second copy of it is a duplicate.
  CHECK(tracker.observe("n", "s", 999, sent_at(999)).kind == Kind::late);
  CHECK(tracker.observe("n", "s", 999, sent_at(999)).kind == Kind::duplicate);
}

TEST_CASE("output: a sender that starts again from a small seq is a restart", "[output][sequence]") {
  SequenceTracker tracker;
  for (std::uint64_t seq = 0; seq < 500; ++seq) tracker.observe("ugv1", "a", seq, sent_at(seq));
  // The daemon restarts 2 s after its last datagram and counts from 0 again.
  const auto restart_ns = sent_at(499) + 2 * second;
  const auto event = tracker.observe("ugv1", "a", 0, restart_ns);
  CHECK(event.kind == Kind::restart);
  CHECK(event.previous == 499);
  CHECK(tracker.counters("ugv1", "a")->restarts == 1);
  CHECK(tracker.observe("ugv1", "a", 1, restart_ns + 25'000'000).kind == Kind::next);
  CHECK(tracker.counters("ugv1", "a")->lost == 0);
}

TEST_CASE("output: a restart shortly after the start is told from reordering by sent_ns",
          "[output][sequence]") {
  SequenceTracker tracker;
  for (std::uint64_t seq = 0; seq <= 5; ++seq) tracker.observe("ugv1", "a", seq, sent_at(seq));
  // Backwards by 3, sent earlier: reordered in the network, a duplicate here.
  CHECK(tracker.observe("ugv1", "a", 2, sent_at(2)).kind == Kind::duplicate);
  // Backwards by 5 to 0, sent later: the sender started over.
  CHECK(tracker.observe("ugv1", "a", 0, sent_at(5) + second).kind == Kind::restart);
  // Same seq as the newest, sent later: started over again.
  CHECK(tracker.observe("ugv1", "a", 0, sent_at(5) + 2 * second).kind == Kind::restart);
  CHECK(tracker.counters("ugv1", "a")->restarts == 2);
}

TEST_CASE("output: going backwards by more than the window is a restart", "[output][sequence]") {
  SequenceTracker tracker;
  tracker.observe("ugv1", "a", 10'000, sent_at(10'000));
  const auto event = tracker.observe("ugv1", "a", 10'000 - SequenceTracker::reorder_window - 1, sent_at(1));
  CHECK(event.kind == Kind::restart);
}

TEST_CASE("output: senders are told apart by node and by source", "[output][sequence]") {
  SequenceTracker tracker;
  CHECK(tracker.observe("ugv1", "10.0.0.1:1", 5, sent_at(5)).kind == Kind::first);
  CHECK(tracker.observe("ugv2", "10.0.0.1:1", 50, sent_at(50)).kind == Kind::first);
  CHECK(tracker.observe("ugv1", "10.0.0.2:1", 500, sent_at(500)).kind == Kind::first);
  CHECK(tracker.observe("ugv1", "10.0.0.1:1", 6, sent_at(6)).kind == Kind::next);
  CHECK(tracker.observe("ugv2", "10.0.0.1:1", 51, sent_at(51)).kind == Kind::next);
  // A node name containing the separator does not collide with another pair.
  CHECK(tracker.observe("ugv1@10.0.0.1:1", "", 7, sent_at(7)).kind == Kind::first);
  CHECK(tracker.senders() == 4);
}

TEST_CASE("output: the tracker follows a bounded number of senders", "[output][sequence]") {
  SequenceTracker tracker(3);
  tracker.observe("a", "s", 1, sent_at(1));
  tracker.observe("b", "s", 1, sent_at(1));
  tracker.observe("c", "s", 1, sent_at(1));
  tracker.observe("a", "s", 2, sent_at(2));  // b is now the one heard from longest ago
  tracker.observe("d", "s", 1, sent_at(1));
  CHECK(tracker.senders() == 3);
  CHECK(tracker.counters("b", "s") == nullptr);
  CHECK(tracker.counters("a", "s") != nullptr);
  CHECK(tracker.observe("b", "s", 2, sent_at(2)).kind == Kind::first);
}
