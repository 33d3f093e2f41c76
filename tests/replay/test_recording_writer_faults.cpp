// The writer under the faults a recorder meets in the field: a full disk and being killed.
#include <fmt/format.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>
#include <vector>

#include "replay_test_support.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch::replay;
using namespace ugvwatch::replay::testing;
namespace fs = std::filesystem;

namespace {

std::vector<std::byte> payload_for(std::uint64_t i, std::size_t size) {
  auto bytes = pattern_bytes(size, i);
  // Keep the sync word out of payloads so that nothing here depends on resynchronisation luck.
  for (auto& b : bytes) b &= std::byte{0x7F};
  return bytes;
}

// Appends until the disk refuses, checks the refusal, frees space, appends more, and checks that
// the file holds exactly the accepted records and nothing else.
void check_survives_full_disk(const fs::path& dir, const std::function<void()>& fill_disk,
                              const std::function<void()>& free_space, int expected_errno) {
  constexpr std::size_t kPayload = 1000;
  std::vector<std::uint64_t> accepted;
  std::uint64_t next = 0;
  auto writer = RecordingWriter::create(dir, test_manifest(), streams(true, false));
  REQUIRE(writer.ok());
  for (int i = 0; i < 5; ++i, ++next) {
    REQUIRE(writer
                ->append_laser(LaserEventType::received, static_cast<std::int64_t>(next),
                               payload_for(next, kPayload))
                .ok());
    accepted.push_back(next);
  }

  fill_disk();
  std::optional<Error> first_failure;
  for (int attempt = 0; attempt < 1000 && !first_failure; ++attempt, ++next) {
    auto status = writer->append_laser(LaserEventType::received, static_cast<std::int64_t>(next),
                                       payload_for(next, kPayload));
    if (status.ok()) {
      accepted.push_back(next);
    } else {
      first_failure = status.error();
    }
  }
  REQUIRE(first_failure.has_value());
  CHECK(first_failure->system_errno == expected_errno);
  CHECK_THAT(first_failure->message, Catch::Matchers::Contains("laser.rec: record #"));
  CHECK_THAT(first_failure->message,
             Catch::Matchers::Contains("cut back to the end of the last complete record"));
  // The partial record is gone: the file ends exactly after the last accepted record.
  CHECK(fs::file_size(dir / "laser.rec") == writer->laser_counters().bytes_written);

  for (int i = 0; i < 3; ++i, ++next) {
    CHECK_FALSE(writer
                    ->append_laser(LaserEventType::received, static_cast<std::int64_t>(next),
                                   payload_for(next, kPayload))
                    .ok());
  }
  CHECK(writer->laser_counters().records_dropped == 4);

  free_space();
  for (int i = 0; i < 3; ++i, ++next) {
    REQUIRE(writer
                ->append_laser(LaserEventType::received, static_cast<std::int64_t>(next),
                               payload_for(next, kPayload))
                .ok());
    accepted.push_back(next);
  }
  REQUIRE(writer->close().ok());
  CHECK(writer->laser_counters().records_written == accepted.size());

  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  for (const auto i : accepted) {
    INFO("record " << i);
    const auto event = reader->next_laser();
    REQUIRE(event.has_value());
    CHECK(event->host_ns == static_cast<std::int64_t>(i));
    CHECK(same_bytes(event->bytes, payload_for(i, kPayload)));
  }
  CHECK_FALSE(reader->next_laser().has_value());
  CHECK(reader->issues().empty());
}

// Restores the file size limit and the SIGXFSZ disposition however the test ends.
class FileSizeLimit {
 public:
  FileSizeLimit() {
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &original_) == 0);
    previous_handler_ = ::signal(SIGXFSZ, SIG_IGN);  // so the write fails with EFBIG instead of killing us
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  ~FileSizeLimit() {
    restore();
    ::signal(SIGXFSZ, previous_handler_);
  }
  void limit_to(std::uint64_t bytes) const {
    rlimit limited = original_;
    limited.rlim_cur = static_cast<rlim_t>(bytes);
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &limited) == 0);
  }
  void restore() const { ::setrlimit(RLIMIT_FSIZE, &original_); }

 private:
  rlimit original_{};
  sighandler_t previous_handler_ = SIG_DFL;
};

}  // namespace

TEST_CASE("replay: a write cut short by the file size limit is undone and later writes succeed",
          "[replay][faults]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  FileSizeLimit limit;
  // Room for two more 1024-byte records, then the third is cut in the middle.
  check_survives_full_disk(
      dir, [&] { limit.limit_to(fs::file_size(dir / "laser.rec") + 2 * 1024 + 500); },
      [&] { limit.restore(); }, EFBIG);
}

TEST_CASE("replay: a full file system (tmpfs) is survived without a torn record", "[replay][faults]") {
  TempDir scratch;
  const auto mount_point = scratch / "small-disk";
  fs::create_directories(mount_point);
  if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=64k") != 0) {
    // Not permitted here (no CAP_SYS_ADMIN): exercise the same path with the file size limit.
    WARN("cannot mount a tmpfs (" << std::strerror(errno) << "); using RLIMIT_FSIZE instead");
    FileSizeLimit limit;
    const auto dir = scratch / "rec";
    check_survives_full_disk(
        dir, [&] { limit.limit_to(fs::file_size(dir / "laser.rec") + 3000); }, [&] { limit.restore(); },
        EFBIG);
    return;
  }
  struct Unmount {
    fs::path where;
    ~Unmount() { ::umount2(where.c_str(), MNT_DETACH); }
  } unmount{mount_point};
  check_survives_full_disk(
      mount_point / "rec", [] {},
      [&] { REQUIRE(::mount("tmpfs", mount_point.c_str(), "tmpfs", MS_REMOUNT, "size=1m") == 0); }, ENOSPC);
}

TEST_CASE("replay: a recorder killed with SIGKILL leaves every completed record readable",
          "[replay][faults]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  constexpr std::size_t kPayload = 256 * 1024;  // large, so the kill is likely to land mid-write
  // Record i is a slice of one precomputed buffer, so the child spends its time in write(2).
  const auto source = payload_for(0, kPayload + 1000);
  const auto payload_of = [&](std::uint64_t i) {
    return std::span<const std::byte>(source).subspan(i % 1000, kPayload / 2 + i % 1000);
  };
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    auto writer = RecordingWriter::create(dir, test_manifest(), streams(true, false, std::chrono::hours(1)));
    if (!writer.ok()) ::_exit(3);
    for (std::uint64_t i = 0;; ++i) {
      (void)writer->append_laser(LaserEventType::received, static_cast<std::int64_t>(i), payload_of(i));
    }
  }
  // Wait (bounded) until a few dozen records are on disk, then kill without warning.
  const auto size_so_far = [&] {
    std::error_code ec;
    const auto size = fs::file_size(dir / "laser.rec", ec);
    return ec ? 0 : size;  // not created yet
  };
  for (int i = 0; i < 20000 && size_so_far() < 40 * kPayload; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(fs::file_size(dir / "laser.rec") >= 40 * kPayload);

  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  std::uint64_t count = 0;
  while (auto event = reader->next_laser()) {
    INFO("record " << count);
    REQUIRE(event->host_ns == static_cast<std::int64_t>(count));
    REQUIRE(same_bytes(event->bytes, payload_of(count)));
    ++count;
  }
  CHECK(count >= 40);
  REQUIRE(reader->issues().size() <= 1);
  if (!reader->issues().empty()) CHECK(reader->issues().front().kind == ReadIssue::Kind::torn_tail);
  // Everything in the file is accounted for: the records read plus a torn tail, if any.
  std::uint64_t expected_size = 16;
  for (std::uint64_t i = 0; i < count; ++i) expected_size += 24 + kPayload / 2 + i % 1000;
  const std::uint64_t torn = reader->issues().empty() ? 0 : reader->issues().front().bytes_skipped;
  CHECK(fs::file_size(dir / "laser.rec") == expected_size + torn);
}
