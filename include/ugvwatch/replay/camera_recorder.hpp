// Records the camera's frames into camera.rec, losslessly and with their driver stamps.
//
// The camera calls on_frame on its driver thread, so a frame is only copied into a preallocated
// slot and handed to a writer thread of the recorder's own: disk latency (or a full disk) never
// reaches the camera. If the writer falls behind by more than the pool holds, frames are dropped
// and counted; replay then shows them as gaps in seq.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "ugvwatch/frame.hpp"
#include "ugvwatch/replay/recording_writer.hpp"
#include "ugvwatch/replay/slot_writer.hpp"

namespace ugvwatch::replay {

struct CameraRecorderCounters {
  std::uint64_t frames = 0;           // handed to the writer
  std::uint64_t queue_overflows = 0;  // dropped because the writer was behind
  std::uint64_t write_failures = 0;   // the writer reported an error (disk full, I/O)
};

class CameraRecorder {
 public:
  static constexpr std::size_t kDefaultSlots = 16;

  // Writes through `writer`, which must outlive the recorder. Every slot is reserved for frames of
  // `max_frame_bytes` (stride x height); a larger frame grows its slot once, on first use.
  CameraRecorder(RecordingWriter& writer, std::size_t max_frame_bytes, std::size_t slots = kDefaultSlots);
  ~CameraRecorder();
  CameraRecorder(const CameraRecorder&) = delete;
  CameraRecorder& operator=(const CameraRecorder&) = delete;

  // The camera's frame callback (or part of it). Never blocks. Only one thread may call it.
  void on_frame(const Frame& frame);

  // Writes what is queued, then stops the writer thread. Later frames are ignored.
  void stop();

  [[nodiscard]] CameraRecorderCounters counters() const;
  [[nodiscard]] std::string last_error() const;

 private:
  struct Slot {
    FrameHeader header;
    std::vector<std::byte> pixels;
  };

  std::atomic<std::uint64_t> frames_{0};
  SlotWriter<Slot> writer_;
};

}  // namespace ugvwatch::replay
