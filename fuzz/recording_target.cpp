// Recordings: the input becomes the laser or camera stream file of an otherwise valid recording in
// a scratch directory (tmpfs when there is one), read back by every reader of recordings.
//
// Input: byte 0 holds flags, the rest is the stream file.
//   bit 0: repair the CRC of every record whose framing fits, so that mutations of a record's content
//          reach the layers above the CRC check instead of all ending as "corrupt data";
//   bit 1: the file is camera.rec (else laser.rec);
//   bit 2: the input brings its own 16-byte file header (else a valid one is put in front).
#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fuzz_targets.hpp"
#include "record_framing.hpp"
#include "ugvwatch/replay/camera_replay.hpp"
#include "ugvwatch/replay/laser_replay.hpp"
#include "ugvwatch/replay/manifest.hpp"
#include "ugvwatch/replay/recording_reader.hpp"

namespace ugvwatch::fuzz {

namespace {

namespace fs = std::filesystem;

using namespace framing;

void repair_crcs(std::vector<std::uint8_t>& file) {
  std::size_t pos = kFileHeaderSize;
  while (pos + kRecordOverhead <= file.size()) {
    if (load_u32(file.data() + pos) != kSyncWord) {
      ++pos;
      continue;
    }
    const std::uint32_t length = load_u32(file.data() + pos + 16);
    if (length > kMaxPayload || length > file.size() - pos - kRecordOverhead) {
      ++pos;
      continue;
    }
    const std::size_t covered = kRecordHeaderSize + length;
    store_u32(file.data() + pos + covered, crc32_of(file.data() + pos, covered));
    pos += covered + 4;
  }
}

// One directory for the whole fuzzing process, holding a valid manifest; removed at exit.
class ScratchRecording {
 public:
  ScratchRecording() {
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    std::string pattern = (base / "ugvwatch-fuzz-recording-XXXXXX").string();
    require(::mkdtemp(pattern.data()) != nullptr, "a scratch directory can be created");
    dir_ = pattern;
    replay::Manifest manifest;
    manifest.format_version = 1;
    manifest.created_ns = 1'765'700'000'000'000'000;
    manifest.node = "fuzz";
    std::ofstream(dir_ / "manifest.json") << replay::manifest_to_json(manifest);
  }
  ScratchRecording(const ScratchRecording&) = delete;
  ScratchRecording& operator=(const ScratchRecording&) = delete;
  ~ScratchRecording() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  // Makes `file` the recording's only stream file.
  void hold_only(const char* name, const char* other, const std::vector<std::uint8_t>& file) {
    std::error_code ignored;
    fs::remove(dir_ / other, ignored);
    std::ofstream out(dir_ / name, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
    require(static_cast<bool>(out.flush()), "the stream file can be written");
  }
  [[nodiscard]] const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

ScratchRecording& scratch() {
  static ScratchRecording recording;
  return recording;
}

// Every byte after the file header is either in a record returned or in a reported issue.
void read_every_event(const fs::path& dir, std::size_t file_size) {
  auto reader = replay::RecordingReader::open(dir);
  if (!reader) return;
  std::uint64_t returned_bytes = 0;
  std::uint64_t laser_events = 0;
  std::uint64_t frames = 0;
  while (auto event = reader->next_event()) {
    if (const auto* laser = std::get_if<replay::LaserEvent>(&*event)) {
      require(replay::is_defined(laser->type), "a laser event has a defined type");
      returned_bytes += laser->bytes.size() + kRecordOverhead;
      ++laser_events;
    } else {
      const auto& frame = std::get<replay::CameraFrame>(*event);
      require(replay::check_frame_header(frame.header, frame.pixels.size()).ok(),
              "a returned frame is consistent");
      require(frame.pixels.size() == std::uint64_t{frame.header.stride} * frame.header.height,
              "a frame's pixels are stride x height bytes");
      returned_bytes += frame.pixels.size() + kFramePayloadHeaderSize + kRecordOverhead;
      ++frames;
    }
  }
  std::uint64_t skipped_bytes = 0;
  for (const auto& issue : reader->issues()) {
    require(!issue.message.empty(), "an issue says what is wrong");
    require(issue.offset >= kFileHeaderSize && issue.offset + issue.bytes_skipped <= file_size,
            "an issue lies inside the stream, after its header");
    skipped_bytes += issue.bytes_skipped;
  }
  require(returned_bytes + skipped_bytes == file_size - kFileHeaderSize,
          "every byte of a stream is returned in a record or reported as skipped");
  require(reader->laser_records_read() == laser_events && reader->camera_records_read() == frames,
          "the record counters count the records returned");
}

void replay_laser(const fs::path& dir) {
  auto replay = replay::LaserReplay::open(dir);
  require(replay.ok(), "a recording that opened once opens again for laser replay");
  std::uint64_t scans = 0;
  while (const Scan* scan = replay->next_scan()) {
    require(scan->seq == scans++, "replayed scans are numbered without gaps");
    require(scan->intensities.empty() || scan->intensities.size() == scan->ranges_mm.size(),
            "intensities, when present, match the ranges one for one");
    require(!scan->ranges_mm.empty(), "a replayed scan has values");
  }
  require(replay->counters().scans == scans, "the replay counts the scans it delivered");
}

void replay_camera(const fs::path& dir) {
  auto replay = replay::CameraReplay::open(dir);
  require(replay.ok(), "a recording that opened once opens again for camera replay");
  std::uint64_t frames = 0;
  while (const Frame* frame = replay->next_frame()) {
    ++frames;
    require(frame->width > 0 && frame->height > 0 && frame->stride >= frame->width,
            "a replayed frame has a size");
    require(frame->pixels.size() >=
                static_cast<std::size_t>(frame->stride) * static_cast<std::size_t>(frame->height),
            "a replayed frame holds stride x height mono8 pixels");
  }
  require(replay->counters().frames == frames, "the replay counts the frames it delivered");
}

}  // namespace

void fuzz_recording(Input input) {
  if (input.empty()) return;
  const std::uint8_t flags = input[0];
  const bool camera = (flags & 2u) != 0;
  const bool own_header = (flags & 4u) != 0;
  std::vector<std::uint8_t> file = own_header ? std::vector<std::uint8_t>{} : file_header(camera ? 2 : 1);
  file.insert(file.end(), input.begin() + 1, input.end());
  if ((flags & 1u) != 0) repair_crcs(file);

  auto& recording = scratch();
  const char* name = camera ? "camera.rec" : "laser.rec";
  recording.hold_only(name, camera ? "laser.rec" : "camera.rec", file);

  const auto opened = replay::RecordingReader::open(recording.dir());
  if (!opened) {
    require(!opened.error().message.empty(), "a refused recording says why");
    require(own_header, "a recording with a valid manifest and stream header opens");
    return;
  }
  read_every_event(recording.dir(), file.size());
  if (camera)
    replay_camera(recording.dir());
  else
    replay_laser(recording.dir());
}

}  // namespace ugvwatch::fuzz
