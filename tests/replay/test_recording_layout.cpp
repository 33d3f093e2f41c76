// The bytes on disk are the contract with other tools: pin them to docs/formats.md.
#include <catch2/catch.hpp>

#include "replay_test_support.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch::replay;
using namespace ugvwatch::replay::testing;

TEST_CASE("replay: reference CRC-32 is the standard one", "[replay][layout]") {
  // The check value of CRC-32/ISO-HDLC, the CRC of zlib, PNG and Python's zlib.crc32.
  CHECK(reference_crc32(bytes_of("123456789")) == 0xCBF43926u);
}

TEST_CASE("replay: laser.rec holds exactly the documented header and record bytes", "[replay][layout]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  {
    auto writer = RecordingWriter::create(dir, test_manifest("ugv1", 1), streams(true, false));
    REQUIRE(writer.ok());
    REQUIRE(writer->append_laser(LaserEventType::sent, 0x0102030405060708, bytes_of("AB")).ok());
    REQUIRE(writer->append_laser(LaserEventType::received, -2, {}).ok());
    REQUIRE(writer->close().ok());
  }
  std::vector<std::byte> expected = spec_file_header(1, 1);
  const auto first = spec_record(2, 0, 0, 0x0102030405060708, bytes_of("AB"));
  const auto second = spec_record(1, 0, 0, -2, {});
  expected.insert(expected.end(), first.begin(), first.end());
  expected.insert(expected.end(), second.begin(), second.end());

  const auto actual = read_file(dir / "laser.rec");
  CHECK(actual == expected);
  CHECK_FALSE(std::filesystem::exists(dir / "camera.rec"));
}

TEST_CASE("replay: camera.rec frame payload is the documented frame header then the pixels",
          "[replay][layout]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  const auto pixels = pattern_bytes(3 * 2, 7);  // mono8, 2 wide with stride 3, 2 rows
  {
    auto writer = RecordingWriter::create(dir, test_manifest("ugv1", 1), streams(false, true));
    REQUIRE(writer.ok());
    const FrameHeader header{.sequence = 0x1122334455667788,
                             .exposure_ns = 123456789,
                             .received_ns = 124000000,
                             .width = 2,
                             .height = 2,
                             .format = PixelFormat::mono8,
                             .stride = 3};
    REQUIRE(writer->append_frame(header, pixels).ok());
  }
  std::vector<std::byte> payload;
  put_u64(payload, 0x1122334455667788);
  put_u64(payload, 123456789);
  put_u32(payload, 2);
  put_u32(payload, 2);
  payload.insert(payload.end(), {std::byte{'G'}, std::byte{'R'}, std::byte{'E'}, std::byte{'Y'}});
  put_u32(payload, 3);
  payload.insert(payload.end(), pixels.begin(), pixels.end());
  std::vector<std::byte> expected = spec_file_header(1, 2);
  const auto record = spec_record(0x10, 0, 0, 124000000, payload);
  expected.insert(expected.end(), record.begin(), record.end());

  CHECK(read_file(dir / "camera.rec") == expected);
}

TEST_CASE("replay: manifest.json carries the documented fields", "[replay][layout]") {
  TempDir scratch;
  const auto dir = scratch / "rec";
  {
    auto writer = RecordingWriter::create(
        dir,
        Manifest{.created_ns = 1765700000123456789, .node = "ugv1", .sources = {{"laser", "tcp://x:1"}}});
    REQUIRE(writer.ok());
  }
  const auto text = text_of(read_file(dir / "manifest.json"));
  CHECK_THAT(text, Catch::Matchers::Contains("\"format\": \"ugvwatch-recording\""));
  CHECK_THAT(text, Catch::Matchers::Contains("\"format_version\": 1"));
  CHECK_THAT(text, Catch::Matchers::Contains("\"created_ns\": 1765700000123456789"));
  CHECK_THAT(text, Catch::Matchers::Contains("\"node\": \"ugv1\""));
  CHECK_THAT(text, Catch::Matchers::Contains("\"laser\": \"tcp://x:1\""));
  CHECK_FALSE(std::filesystem::exists(dir / "manifest.json.tmp"));
}
