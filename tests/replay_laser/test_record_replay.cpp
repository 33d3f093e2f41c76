// Record the live driver's conversation with the simulated sensor, replay it, and get the very
// same scans; cut the recording anywhere inside a record and get every scan before the cut.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <thread>

#include "record_layout.hpp"
#include "support/pattern_source.hpp"
#include "support/scan_collector.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/replay/laser_recorder.hpp"
#include "ugvwatch/replay/laser_replay.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/sim/recording_scan_source.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using ugvwatch::testing::TempDir;

std::vector<Scan> record_live(const fs::path& dir, std::size_t count, sim::SensorFaults faults = {}) {
  sim::SimulatedSensorOptions sensor_options;
  sensor_options.faults = faults;
  sim::SimulatedSensor sensor(sensor_options, std::make_unique<testing::PatternSource>());
  sensor.start();
  replay::Manifest manifest;
  manifest.node = "test";
  auto writer = replay::RecordingWriter::create(dir, manifest, replay::RecordingOptions{true, false});
  INFO((writer.ok() ? std::string() : writer.error().message));
  REQUIRE(writer.ok());
  testing::ScanCollector live;
  {
    replay::LaserRecorder recorder(writer.value());
    hokuyo::HokuyoDriverOptions options;
    options.host = "127.0.0.1";
    options.port = sensor.port();
    options.backoff_min = 20ms;
    hokuyo::HokuyoDriver driver(options, [&](const Scan& s) { live.add(s); }, {}, &recorder);
    driver.start();
    REQUIRE(live.wait_for(count, 10s));
    driver.stop();
    recorder.stop();
    CHECK(recorder.counters().queue_overflows == 0);
  }
  REQUIRE(writer->close().ok());
  sensor.stop();
  return live.scans();
}

std::vector<Scan> replay_all(const fs::path& dir) {
  auto replay = replay::LaserReplay::open(dir);
  REQUIRE(replay.ok());
  std::vector<Scan> out;
  while (const Scan* s = replay->next_scan()) out.push_back(*s);
  return out;
}

// Byte offsets at which each laser record starts, and the file size (docs/formats.md layout).
std::vector<std::uint64_t> record_offsets(const fs::path& dir) {
  auto reader = replay::RecordingReader::open(dir);
  REQUIRE(reader.ok());
  std::vector<std::uint64_t> offsets;
  std::uint64_t offset = replay::layout::kFileHeaderSize;
  while (const auto event = reader->next_laser()) {
    offsets.push_back(offset);
    offset += replay::layout::kRecordOverhead + event->bytes.size();
  }
  offsets.push_back(offset);
  CHECK(offset == fs::file_size(dir / "laser.rec"));
  return offsets;
}

void copy_truncated(const fs::path& from, const fs::path& to, std::uint64_t laser_bytes) {
  fs::create_directories(to);
  fs::copy_file(from / "manifest.json", to / "manifest.json", fs::copy_options::overwrite_existing);
  fs::copy_file(from / "laser.rec", to / "laser.rec", fs::copy_options::overwrite_existing);
  fs::resize_file(to / "laser.rec", laser_bytes);
}

bool is_prefix(const std::vector<Scan>& prefix, const std::vector<Scan>& whole) {
  if (prefix.size() > whole.size()) return false;
  return std::equal(prefix.begin(), prefix.end(), whole.begin());
}

}  // namespace

TEST_CASE("record then replay gives the identical scans", "[replay][socket]") {
  const TempDir dir;
  const auto live = record_live(dir.path(), 30);
  const auto replayed = replay_all(dir.path());
  // The recording may hold a scan or two that arrived while the driver was being stopped.
  REQUIRE(replayed.size() >= live.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    INFO("scan " << i);
    CHECK(replayed[i] == live[i]);  // ranges, geometry, device_ms, host_ns, received_ns, seq
  }
}

TEST_CASE("record then replay with a faulty sensor gives the identical scans", "[replay][socket][fault]") {
  const TempDir dir;
  sim::SensorFaults faults;
  faults.bad_checksum_every = 5;
  faults.disconnect_after = 12;
  faults.split_writes = true;
  const auto live = record_live(dir.path(), 30, faults);
  const auto replayed = replay_all(dir.path());
  REQUIRE(replayed.size() >= live.size());
  for (std::size_t i = 0; i < live.size(); ++i) CHECK(replayed[i] == live[i]);
}

TEST_CASE("a recording cut inside a record replays everything before the cut", "[replay][socket]") {
  const TempDir dir;
  record_live(dir.path(), 12);
  const auto whole = replay_all(dir.path());
  const auto offsets = record_offsets(dir.path());
  REQUIRE(offsets.size() > 10);

  // The last record of the file, and a record in the middle that carries scan data.
  const std::size_t last = offsets.size() - 2;
  std::size_t middle = last / 2;
  while (offsets[middle + 1] - offsets[middle] < 1000) ++middle;  // a received chunk with scans
  for (const auto record : {middle, last}) {
    const TempDir cut_dir;
    copy_truncated(dir.path(), cut_dir.path(), offsets[record]);
    const auto before = replay_all(cut_dir.path());
    CHECK(is_prefix(before, whole));
    // Shrink one copy a byte at a time, from the record's last byte down to its first.
    copy_truncated(dir.path(), cut_dir.path(), offsets[record + 1] - 1);
    for (auto length = offsets[record + 1] - 1; length >= offsets[record]; --length) {
      fs::resize_file(cut_dir.path() / "laser.rec", length);
      const auto replayed = replay_all(cut_dir.path());
      INFO("record " << record << " cut at byte " << length);
      REQUIRE(replayed.size() == before.size());
      REQUIRE(is_prefix(replayed, whole));
    }
  }
}

TEST_CASE("a recording served by the simulated sensor reaches a live driver unchanged", "[replay][socket]") {
  const TempDir dir;
  record_live(dir.path(), 20);
  const auto recorded = replay_all(dir.path());
  REQUIRE(recorded.size() >= 20);

  auto source = sim::RecordingScanSource::open(dir.path(), false);
  REQUIRE(source.ok());
  sim::SimulatedSensor sensor({}, std::move(source).value());
  sensor.start();
  testing::ScanCollector live;
  hokuyo::HokuyoDriverOptions options;
  options.host = "127.0.0.1";
  options.port = sensor.port();
  hokuyo::HokuyoDriver driver(options, [&](const Scan& s) { live.add(s); }, {});
  driver.start();
  REQUIRE(live.wait_for(recorded.size(), 10s));
  driver.stop();
  sensor.stop();
  const auto served = live.scans();
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    INFO("scan " << i);
    CHECK(served[i].ranges_mm == recorded[i].ranges_mm);
    CHECK(served[i].intensities.empty());  // MD: the driver asked for ranges only
  }
}
