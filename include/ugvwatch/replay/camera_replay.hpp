// Frames from the camera part of a recording, as the camera delivered them: seq, exposure stamp,
// arrival stamp, mono8 pixels (frames stored in another pixel format are converted like live ones).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>

#include "ugvwatch/camera/mono8_converter.hpp"
#include "ugvwatch/frame.hpp"
#include "ugvwatch/replay/recording_reader.hpp"

namespace ugvwatch::replay {

struct CameraReplayCounters {
  std::uint64_t frames = 0;             // returned
  std::uint64_t conversion_errors = 0;  // records whose pixels could not be made mono8 (skipped, logged)
};

class CameraReplay {
 public:
  // Fails like RecordingReader::open, and when the recording has no camera stream.
  static Result<CameraReplay> open(const std::filesystem::path& dir);
  explicit CameraReplay(RecordingReader reader);

  // Added to every frame's stamps (a soak replays a recording pass after pass, each pass later than
  // the one before, as the laser replay's offset does). Set before the first next_frame().
  void set_time_offset(std::int64_t offset_ns) { offset_ns_ = offset_ns; }

  // The next frame, as fast as the file reads; nullptr at the end of the recording. The frame (and
  // its pixel buffer, reused) stays valid until the next call.
  const Frame* next_frame();

  // Every frame in order, each delivered when it is due at `speed` by its arrival stamp (see
  // ReplayClock; 0 = as fast as possible), until the end or until `keep_going` returns false.
  // Returns the frames delivered.
  std::uint64_t run(
      double speed, const std::function<void(const Frame&)>& on_frame,
      const std::function<bool()>& keep_going = [] { return true; });

  [[nodiscard]] const CameraReplayCounters& counters() const { return counters_; }
  [[nodiscard]] const RecordingReader& reader() const { return reader_; }

 private:
  RecordingReader reader_;
  camera::Mono8Converter converter_;
  Frame frame_;
  CameraReplayCounters counters_;
  std::int64_t offset_ns_ = 0;
};

}  // namespace ugvwatch::replay
