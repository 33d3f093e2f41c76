// A trained cutout network (docs/laser.md, "The cutout network"): which windows it reads, how its
// output is calibrated, and the network itself (ONNX, run by OpenCV's dnn module).
//
// Two forms share the file format and the network's front: `cluster` scores one window centred on
// each segmented cluster (output: one logit per window, the P_laser path of the boosted model);
// `point` scores a window centred on every reading and also regresses where the person's centre
// lies from it (outputs: logit, offset along and across the line of sight in metres), the design
// of DROW and DR-SPAAM whose votes are then grouped into detections.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/laser/calibration.hpp"
#include "ugvwatch/laser/cutout.hpp"

namespace ugvwatch::laser {

inline constexpr std::string_view kCnnModelFileMagic = "ugvwatch-laser-cnn";
inline constexpr int kCnnModelFileVersion = 1;

enum class CutoutForm { cluster, point };
[[nodiscard]] std::string_view cutout_form_name(CutoutForm form);

// How the per-point form turns votes into detections.
struct PointVoting {
  std::size_t stride = 1;       // a window at every stride-th reading of a cluster
  double group_radius_m = 0.3;  // votes this close to a cluster's strongest vote are averaged
};

struct CnnModelInfo {
  CutoutForm form = CutoutForm::cluster;
  CutoutParams cutout;
  PlattParams platt;     // applied to the network's logit
  PointVoting voting;    // per-point form only
  std::string trainer;   // the command that trained it, as written by the trainer
};

class CnnModel {
 public:
  // Throws std::invalid_argument when the network cannot be read by OpenCV or does not map a batch
  // of `info.cutout.points` windows to the outputs of `info.form`.
  CnnModel(CnnModelInfo info, std::vector<char> onnx);
  // A copy runs its own instance of the network: OpenCV's Net is not safe to run from two threads.
  CnnModel(const CnnModel& other);
  CnnModel& operator=(const CnnModel& other);
  CnnModel(CnnModel&&) noexcept;
  CnnModel& operator=(CnnModel&&) noexcept;
  ~CnnModel();

  [[nodiscard]] const CnnModelInfo& info() const { return info_; }
  [[nodiscard]] const std::vector<char>& onnx() const { return *onnx_; }
  // Network outputs per window: 1 (cluster form) or 3 (point form).
  [[nodiscard]] std::size_t outputs() const { return info_.form == CutoutForm::cluster ? 1 : 3; }

  // Runs the network on `count` windows stored one after the other in `windows` (count x points
  // values) in one batch; `out` receives count x outputs() values. Not const: the network keeps
  // its buffers between calls so that a scan allocates nothing once warm.
  void run(std::span<const float> windows, std::size_t count, std::span<float> out);

  friend bool operator==(const CnnModel& a, const CnnModel& b);

 private:
  struct Network;
  static std::unique_ptr<Network> open_network(const std::vector<char>& onnx);
  CnnModelInfo info_;
  std::shared_ptr<const std::vector<char>> onnx_;
  std::unique_ptr<Network> network_;
};

// File format: a text header of "key value" lines, then the ONNX bytes (docs/laser.md):
//   ugvwatch-laser-cnn 1
//   form <cluster|point>
//   cutout_width_m <m>  cutout_depth_m <m>  cutout_points <n>   (one per line)
//   platt_a <A>  platt_b <B>
//   [vote_stride <n>  vote_group_radius_m <m>]   (point form)
//   [trainer <command line>]
//   onnx_bytes <n>
//   <n bytes of ONNX>
// Errors are ModelFileError (model_io.hpp) naming the line.
void write_cnn_model(std::ostream& out, const CnnModel& model);
[[nodiscard]] CnnModel read_cnn_model(std::istream& in, std::string_view source_name = "<model>");
void save_cnn_model(const std::filesystem::path& path, const CnnModel& model);
[[nodiscard]] CnnModel load_cnn_model(const std::filesystem::path& path);

}  // namespace ugvwatch::laser
