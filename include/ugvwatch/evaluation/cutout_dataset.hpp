// The training set of the cutout network (docs/laser.md, "Training the cutout network"): the same
// labelled clusters the boosted model trains on, simulated and real, written as windows of the
// range profile for the trainer (tools/train-laser-cnn, PyTorch) to read.
//
// File: one JSON header line, then fixed-size little-endian records until the end of the file:
//   {"format": "ugvwatch-cutouts", "version": 1, "points": P, "point_windows": K,
//    "width_m": W, "depth_m": D, "record_bytes": N, "command": "..."}
//   record: int8 label (+1 person, -1 not), uint8 source (0 simulated, 1 real), uint8 block (real
//           time block, 255 for simulated), uint8 in_arc, uint32 run, uint32 scan,
//           float32 range_m, float32 bearing_rad, float32 window[P] (centred on the cluster),
//           uint8 point_count, 3 bytes padding, float32 point_window[K][P] (centred on point_count
//           readings spread over the cluster; unused ones zero), float32 offset[K][2] (from each of
//           those readings to the cluster's centroid: along and across its line of sight, m).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/laser/cutout.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::evaluation {

enum class CutoutSource : std::uint8_t { simulated = 0, real = 1 };

struct CutoutRecordOrigin {
  CutoutSource source = CutoutSource::simulated;
  std::uint8_t block = 255;
  bool in_arc = false;
  std::uint32_t run = 0;
  std::uint32_t scan = 0;
};

class CutoutWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be written, std::invalid_argument
  // for unusable cutout parameters or more than 255 point windows.
  CutoutWriter(const std::filesystem::path& path, const laser::CutoutParams& cutout, std::size_t point_windows,
               const std::string& command);

  void add(const Scan& scan, const laser::Cluster& cluster, int label, const CutoutRecordOrigin& origin);
  // Flushes and checks the stream; throws std::runtime_error on a write error.
  void close();

  [[nodiscard]] std::size_t records() const { return records_; }
  [[nodiscard]] std::size_t positives() const { return positives_; }
  [[nodiscard]] std::size_t record_bytes() const;

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  laser::CutoutParams cutout_;
  std::size_t point_windows_;
  std::vector<float> window_;
  std::vector<char> record_;
  std::size_t records_ = 0;
  std::size_t positives_ = 0;
};

}  // namespace ugvwatch::evaluation
