// A recording that cannot be trusted is refused at open, with a message that says where and why.
#include <catch2/catch.hpp>
#include <filesystem>

#include "replay_test_support.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch::replay;
using namespace ugvwatch::replay::testing;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path make_recording(const TempDir& scratch) {
  const auto dir = scratch / "rec";
  auto writer = RecordingWriter::create(dir, test_manifest("ugv1", 5));
  REQUIRE(writer.ok());
  REQUIRE(writer->append_laser(LaserEventType::received, 1, bytes_of("x")).ok());
  return dir;
}

std::string open_error(const fs::path& dir) {
  auto reader = RecordingReader::open(dir);
  REQUIRE_FALSE(reader.ok());
  return reader.error().message;
}

void patch(const fs::path& path, std::size_t offset, std::initializer_list<std::uint8_t> values) {
  auto bytes = read_file(path);
  for (const auto v : values) bytes.at(offset++) = static_cast<std::byte>(v);
  write_file(path, bytes);
}

}  // namespace

TEST_CASE("replay: open refuses a missing directory and a missing manifest", "[replay][errors]") {
  TempDir scratch;
  CHECK_THAT(open_error(scratch / "nowhere"), Contains("nowhere: not a directory"));
  const auto dir = make_recording(scratch);
  fs::remove(dir / "manifest.json");
  const auto message = open_error(dir);
  CHECK_THAT(message, Contains("manifest.json: missing"));
  CHECK_THAT(message, Contains("not a ugvwatch recording"));
}

TEST_CASE("replay: open refuses a manifest that is not a valid version-1 manifest", "[replay][errors]") {
  TempDir scratch;
  const auto dir = make_recording(scratch);
  const auto manifest_with = [&](const std::string& text) {
    write_file(dir / "manifest.json", bytes_of(text));
    return open_error(dir);
  };
  CHECK_THAT(manifest_with("{\"format\": "), Contains("manifest.json: not valid JSON"));
  CHECK_THAT(manifest_with("[1]"), Contains("is not a JSON object"));
  CHECK_THAT(manifest_with(R"({"format":"other","format_version":1,"created_ns":1,"node":"a"})"),
             Contains(R"("format" is "other", expected "ugvwatch-recording")"));
  CHECK_THAT(manifest_with(R"({"format":"ugvwatch-recording","format_version":2,"created_ns":1,"node":"a"})"),
             Contains("format_version 2 is newer than this program reads (up to 1)"));
  CHECK_THAT(
      manifest_with(R"({"format":"ugvwatch-recording","format_version":"1","created_ns":1,"node":"a"})"),
      Contains(R"("format_version" is "1", expected an integer)"));
  CHECK_THAT(manifest_with(R"({"format":"ugvwatch-recording","format_version":1,"node":"a"})"),
             Contains(R"(has no "created_ns" field)"));
  CHECK_THAT(manifest_with(R"({"format":"ugvwatch-recording","format_version":1,"created_ns":1})"),
             Contains(R"(has no "node" field)"));
  CHECK_THAT(
      manifest_with(
          R"({"format":"ugvwatch-recording","format_version":1,"created_ns":1,"node":"a","sources":{"x":3}})"),
      Contains(R"("sources"."x" is 3, expected a string)"));

  // Fields a later compatible writer may add are ignored.
  write_file(
      dir / "manifest.json",
      bytes_of(
          R"({"format":"ugvwatch-recording","format_version":1,"created_ns":7,"node":"b","extra":[1]})"));
  auto reader = RecordingReader::open(dir);
  REQUIRE(reader.ok());
  CHECK(reader->manifest().node == "b");
  CHECK(reader->manifest().created_ns == 7);
  CHECK(reader->manifest().sources.empty());
}

TEST_CASE("replay: open refuses stream files with a bad header, naming file, offset and problem",
          "[replay][errors]") {
  TempDir scratch;
  const auto dir = make_recording(scratch);
  const auto laser = dir / "laser.rec";
  const auto pristine = read_file(laser);

  SECTION("bad magic") {
    patch(laser, 0, {'X'});
    const auto message = open_error(dir);
    CHECK_THAT(message, Contains("laser.rec: bad magic at offset 0"));
    CHECK_THAT(message, Contains("found 58 47 56 57 52 45 43 00"));
  }
  SECTION("newer version") {
    patch(laser, 8, {2, 0});
    CHECK_THAT(open_error(dir),
               Contains("laser.rec: format version 2 at offset 8 is newer than this program reads"));
  }
  SECTION("version zero") {
    patch(laser, 8, {0, 0});
    CHECK_THAT(open_error(dir), Contains("laser.rec: format version 0 at offset 8 is invalid"));
  }
  SECTION("damaged header") {
    patch(laser, 11, {0x80});
    CHECK_THAT(open_error(dir), Contains("laser.rec: file header CRC at offset 12"));
  }
  SECTION("wrong stream kind") {
    fs::copy_file(dir / "camera.rec", laser, fs::copy_options::overwrite_existing);
    CHECK_THAT(open_error(dir),
               Contains("laser.rec: stream kind 2 (camera) at offset 10, expected 1 (laser)"));
  }
  SECTION("truncated header") {
    fs::resize_file(laser, 10);
    CHECK_THAT(open_error(dir), Contains("laser.rec: file header truncated: the file has 10 byte(s)"));
  }
  SECTION("no stream at all") {
    fs::remove(laser);
    fs::remove(dir / "camera.rec");
    CHECK_THAT(open_error(dir), Contains("holds neither laser.rec nor camera.rec"));
  }
  SECTION("the untouched file opens") {
    write_file(laser, pristine);
    CHECK(RecordingReader::open(dir).ok());
  }
}

TEST_CASE("replay: the writer refuses a directory that is not empty and leaves it untouched",
          "[replay][errors]") {
  TempDir scratch;
  const auto dir = scratch / "busy";
  fs::create_directories(dir);
  write_file(dir / "notes.txt", bytes_of("keep me"));
  auto writer = RecordingWriter::create(dir, test_manifest());
  REQUIRE_FALSE(writer.ok());
  CHECK_THAT(writer.error().message, Contains("busy: refusing to record into a directory that is not empty"));
  CHECK_THAT(writer.error().message, Contains("notes.txt"));
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
  CHECK(text_of(read_file(dir / "notes.txt")) == "keep me");

  // An existing recording is not overwritten either.
  const auto recorded = make_recording(scratch);
  const auto before = read_file(recorded / "laser.rec");
  REQUIRE_FALSE(RecordingWriter::create(recorded, test_manifest()).ok());
  CHECK(read_file(recorded / "laser.rec") == before);

  write_file(scratch / "plain-file", bytes_of("x"));
  auto on_file = RecordingWriter::create(scratch / "plain-file", test_manifest());
  REQUIRE_FALSE(on_file.ok());
  CHECK_THAT(on_file.error().message, Contains("exists and is not a directory"));
}

TEST_CASE("replay: the writer creates missing parent directories and accepts an empty one",
          "[replay][errors]") {
  TempDir scratch;
  CHECK(RecordingWriter::create(scratch / "a" / "b" / "rec", test_manifest()).ok());
  fs::create_directories(scratch / "empty");
  CHECK(RecordingWriter::create(scratch / "empty", test_manifest()).ok());
}

TEST_CASE("replay: the writer rejects invalid requests with a reason and counts them as dropped",
          "[replay][errors]") {
  TempDir scratch;
  CHECK_THAT(RecordingWriter::create(scratch / "x", Manifest{}).error().message,
             Contains("needs a node name"));
  CHECK_THAT(
      RecordingWriter::create(scratch / "y", test_manifest("n"), streams(false, false)).error().message,
      Contains("nothing to record"));

  auto writer = RecordingWriter::create(scratch / "rec", test_manifest());
  REQUIRE(writer.ok());
  const FrameHeader good{.sequence = 3,
                         .exposure_ns = 1,
                         .received_ns = 2,
                         .width = 4,
                         .height = 2,
                         .format = PixelFormat::rgb24,
                         .stride = 12};
  const std::vector<std::byte> pixels(24);

  FrameHeader narrow = good;
  narrow.stride = 11;
  CHECK_THAT(writer->append_frame(narrow, std::vector<std::byte>(22)).error().message,
             Contains("frame 3: stride 11 is less than width 4 x 3 bytes per pixel (rgb24) = 12"));
  CHECK_THAT(writer->append_frame(good, std::vector<std::byte>(23)).error().message,
             Contains("23 pixel bytes given, but stride 12 x height 2 = 24"));
  FrameHeader odd = good;
  odd.format = static_cast<PixelFormat>(0x31313131u);
  CHECK_THAT(writer->append_frame(odd, pixels).error().message, Contains("unknown pixel format 0x31313131"));
  CHECK_THAT(writer->append_laser(static_cast<LaserEventType>(9), 1, {}).error().message,
             Contains("unknown laser event type 9"));
  CHECK(writer->camera_counters().records_dropped == 3);
  CHECK(writer->laser_counters().records_dropped == 1);

  CHECK(writer->append_frame(good, pixels).ok());
  REQUIRE(writer->close().ok());
  const auto after_close = writer->append_frame(good, pixels);
  REQUIRE_FALSE(after_close.ok());
  CHECK_THAT(after_close.error().message, Contains("the stream is closed"));
  CHECK(writer->camera_counters().records_written == 1);
}
