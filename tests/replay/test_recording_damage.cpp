// Torn tails and corrupt records: what survives, what is reported.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <vector>

#include "replay_test_support.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch::replay;
using namespace ugvwatch::replay::testing;
namespace fs = std::filesystem;

namespace {

// Payload of laser record i: distinct content and length, free of the sync word.
std::vector<std::byte> laser_payload(std::size_t i) {
  std::string text = fmt::format("record {} ", i);
  text.append(10 + 7 * i, static_cast<char>('a' + i % 26));
  return bytes_of(text);
}

struct LaserFixture {
  std::vector<std::uint64_t> record_offsets;  // offset of each record in laser.rec
  std::uint64_t file_size = 0;
};

LaserFixture write_laser_recording(const fs::path& dir, std::size_t records) {
  LaserFixture fixture;
  auto writer = RecordingWriter::create(dir, test_manifest("ugv1", 1), streams(true, false));
  REQUIRE(writer.ok());
  for (std::size_t i = 0; i < records; ++i) {
    fixture.record_offsets.push_back(writer->laser_counters().bytes_written);
    REQUIRE(
        writer->append_laser(LaserEventType::received, static_cast<std::int64_t>(100 * i), laser_payload(i))
            .ok());
  }
  fixture.file_size = writer->laser_counters().bytes_written;
  REQUIRE(writer->close().ok());
  return fixture;
}

// Reads every laser record and checks that they are exactly `expected_indices`, in order.
void require_laser_records(RecordingReader& reader, const std::vector<std::size_t>& expected_indices) {
  for (const auto i : expected_indices) {
    INFO("expected record " << i);
    const auto event = reader.next_laser();
    REQUIRE(event.has_value());
    CHECK(event->host_ns == static_cast<std::int64_t>(100 * i));
    CHECK(same_bytes(event->bytes, laser_payload(i)));
  }
  CHECK_FALSE(reader.next_laser().has_value());
}

void flip_byte(const fs::path& path, std::uint64_t offset) {
  auto bytes = read_file(path);
  bytes.at(offset) ^= std::byte{0x5A};
  write_file(path, bytes);
}

}  // namespace

TEST_CASE("replay: truncating inside the last laser record keeps every record before it",
          "[replay][damage]") {
  TempDir scratch;
  const auto original = scratch / "original";
  const auto fixture = write_laser_recording(original, 5);
  const std::uint64_t last = fixture.record_offsets.back();

  for (std::uint64_t cut = last; cut < fixture.file_size; ++cut) {
    INFO("file cut at byte " << cut);
    const auto copy = scratch / fmt::format("cut-{}", cut);
    copy_recording(original, copy);
    fs::resize_file(copy / "laser.rec", cut);

    auto reader = RecordingReader::open(copy);
    REQUIRE(reader.ok());
    require_laser_records(*reader, {0, 1, 2, 3});
    if (cut == last) {
      CHECK(reader->issues().empty());  // a cut between records is a clean end
    } else {
      REQUIRE(reader->issues().size() == 1);
      const auto& issue = reader->issues().front();
      CHECK(issue.kind == ReadIssue::Kind::torn_tail);
      CHECK(issue.offset == last);
      CHECK(issue.bytes_skipped == cut - last);
      CHECK(issue.file == copy / "laser.rec");
      CHECK_THAT(issue.message, Catch::Matchers::Contains("laser.rec"));
      CHECK_THAT(issue.message, Catch::Matchers::Contains(fmt::format("offset {}", last)));
      CHECK_THAT(issue.message, Catch::Matchers::Contains("4 record(s) before it kept"));
    }
    fs::remove_all(copy);
  }
}

TEST_CASE("replay: truncating inside the last camera frame keeps every frame before it", "[replay][damage]") {
  TempDir scratch;
  const auto original = scratch / "original";
  std::vector<std::vector<std::byte>> pixels;
  std::uint64_t last = 0;
  std::uint64_t size = 0;
  const auto header_of = [](std::uint64_t i) {
    return FrameHeader{.sequence = i,
                       .exposure_ns = static_cast<std::int64_t>(1000 + i),
                       .received_ns = static_cast<std::int64_t>(1010 + i),
                       .width = 6,
                       .height = 4,
                       .format = PixelFormat::bgr24,
                       .stride = 20};
  };
  {
    auto writer = RecordingWriter::create(original, test_manifest(), streams(false, true));
    REQUIRE(writer.ok());
    for (std::uint64_t i = 0; i < 3; ++i) {
      pixels.push_back(pattern_bytes(80, 100 + i));
      last = writer->camera_counters().bytes_written;
      REQUIRE(writer->append_frame(header_of(i), pixels.back()).ok());
    }
    size = writer->camera_counters().bytes_written;
  }
  for (std::uint64_t cut = last; cut < size; ++cut) {
    INFO("file cut at byte " << cut);
    const auto copy = scratch / fmt::format("cut-{}", cut);
    copy_recording(original, copy);
    fs::resize_file(copy / "camera.rec", cut);
    auto reader = RecordingReader::open(copy);
    REQUIRE(reader.ok());
    for (std::uint64_t i = 0; i < 2; ++i) {
      const auto frame = reader->next_frame();
      REQUIRE(frame.has_value());
      CHECK(frame->header == header_of(i));
      CHECK(same_bytes(frame->pixels, pixels[i]));
    }
    CHECK_FALSE(reader->next_frame().has_value());
    CHECK(reader->issues().size() == (cut == last ? 0u : 1u));
    fs::remove_all(copy);
  }
}

TEST_CASE("replay: a flipped byte anywhere in a middle record skips only that record", "[replay][damage]") {
  TempDir scratch;
  const auto original = scratch / "original";
  const auto fixture = write_laser_recording(original, 5);
  const std::uint64_t begin = fixture.record_offsets[2];
  const std::uint64_t end = fixture.record_offsets[3];

  for (std::uint64_t at = begin; at < end; ++at) {
    INFO("byte flipped at " << at);
    const auto copy = scratch / fmt::format("flip-{}", at);
    copy_recording(original, copy);
    flip_byte(copy / "laser.rec", at);

    auto reader = RecordingReader::open(copy);
    REQUIRE(reader.ok());
    require_laser_records(*reader, {0, 1, 3, 4});
    REQUIRE(reader->issues().size() == 1);
    const auto& issue = reader->issues().front();
    CHECK(issue.kind == ReadIssue::Kind::corrupt_data);
    CHECK(issue.offset == begin);
    CHECK(issue.bytes_skipped == end - begin);
    CHECK_THAT(issue.message,
               Catch::Matchers::Contains(fmt::format("resumed at the next valid record, at offset {}", end)));
    fs::remove_all(copy);
  }
}

TEST_CASE("replay: a bad CRC in the last record is a torn tail", "[replay][damage]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  const auto fixture = write_laser_recording(dir, 4);
  flip_byte(dir / "laser.rec", fixture.file_size - 1);
  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  require_laser_records(*reader, {0, 1, 2});
  REQUIRE(reader->issues().size() == 1);
  CHECK(reader->issues().front().kind == ReadIssue::Kind::torn_tail);
  CHECK(reader->issues().front().offset == fixture.record_offsets.back());
  CHECK_THAT(reader->issues().front().message, Catch::Matchers::Contains("CRC mismatch"));
}

TEST_CASE("replay: garbage between records is skipped by resynchronising on the sync word",
          "[replay][damage]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  const auto fixture = write_laser_recording(dir, 3);
  auto bytes = read_file(dir / "laser.rec");
  // A well-framed record whose CRC is wrong, then bytes that are no record at all.
  std::vector<std::byte> garbage = spec_record(1, 0, 0, 99, bytes_of("0123456789"));
  garbage.back() ^= std::byte{0x01};
  const auto noise = bytes_of(std::string(30, 'z'));
  garbage.insert(garbage.end(), noise.begin(), noise.end());
  const auto insert_at = static_cast<std::ptrdiff_t>(fixture.record_offsets[1]);
  bytes.insert(bytes.begin() + insert_at, garbage.begin(), garbage.end());
  write_file(dir / "laser.rec", bytes);

  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  require_laser_records(*reader, {0, 1, 2});
  REQUIRE(reader->issues().size() == 1);
  CHECK(reader->issues().front().kind == ReadIssue::Kind::corrupt_data);
  CHECK(reader->issues().front().offset == fixture.record_offsets[1]);
  CHECK(reader->issues().front().bytes_skipped == garbage.size());
}

TEST_CASE("replay: records with an intact CRC but undefined content are skipped and reported",
          "[replay][damage]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  REQUIRE(RecordingWriter::create(dir, test_manifest()).ok());
  auto laser = spec_file_header(1, 1);
  const auto append = [](std::vector<std::byte>& file, const std::vector<std::byte>& record) {
    file.insert(file.end(), record.begin(), record.end());
  };
  append(laser, spec_record(1, 0, 0, 10, bytes_of("ok-1")));
  const std::uint64_t bad_type_offset = laser.size();
  append(laser, spec_record(9, 0, 0, 11, bytes_of("undefined type")));
  const std::uint64_t bad_flags_offset = laser.size();
  append(laser, spec_record(1, 0x80, 0, 12, bytes_of("flags set")));
  append(laser, spec_record(1, 0, 0, 13, bytes_of("ok-2")));
  write_file(dir / "laser.rec", laser);

  auto camera = spec_file_header(1, 2);
  std::vector<std::byte> short_payload(10);
  append(camera, spec_record(0x10, 0, 0, 20, short_payload));
  write_file(dir / "camera.rec", camera);

  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  auto first = reader->next_laser();
  REQUIRE(first.has_value());
  CHECK(text_of(first->bytes) == "ok-1");
  auto second = reader->next_laser();
  REQUIRE(second.has_value());
  CHECK(text_of(second->bytes) == "ok-2");
  CHECK_FALSE(reader->next_laser().has_value());
  CHECK_FALSE(reader->next_frame().has_value());
  CHECK(reader->laser_records_read() == 2);

  REQUIRE(reader->issues().size() == 3);
  for (const auto& issue : reader->issues()) CHECK(issue.kind == ReadIssue::Kind::invalid_record);
  CHECK(reader->issues()[0].offset == bad_type_offset);
  CHECK_THAT(reader->issues()[0].message,
             Catch::Matchers::Contains("type 0x09 is not defined for laser streams"));
  CHECK(reader->issues()[1].offset == bad_flags_offset);
  CHECK_THAT(reader->issues()[1].message, Catch::Matchers::Contains("flags 0x80"));
  CHECK_THAT(reader->issues()[2].message, Catch::Matchers::Contains("camera.rec"));
  CHECK_THAT(reader->issues()[2].message, Catch::Matchers::Contains("shorter than the 32-byte frame header"));
}
