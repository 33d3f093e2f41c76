// The CLEAR MOT metrics of multi-object tracking (Bernardin and Stiefelhagen, "Evaluating Multiple
// Object Tracking Performance: The CLEAR MOT Metrics", EURASIP JIVP 2008), for objects on the
// ground plane with a distance threshold.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "ugvwatch/tracking/assignment_solver.hpp"

namespace ugvwatch::tracking {

// A ground-truth object or a tracker's hypothesis in one frame. Ids are unique within a frame.
struct LabelledPosition {
  std::uint64_t id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct ClearMotCounts {
  std::size_t frames = 0;
  std::size_t ground_truth = 0;     // object instances summed over frames
  std::size_t hypotheses = 0;       // hypothesis instances summed over frames
  std::size_t matches = 0;          // matched pairs (id switches included)
  std::size_t misses = 0;           // objects without a hypothesis
  std::size_t false_positives = 0;  // hypotheses without an object
  std::size_t id_switches = 0;      // an object matched to another hypothesis than last time
  std::size_t fragmentations = 0;   // an object matched again after frames present but missed
  double total_distance_m = 0.0;    // over the matches

  // 1 - (misses + false positives + id switches) / ground truth; NaN without ground truth.
  [[nodiscard]] double mota() const;
  // Mean distance of the matched pairs, metres; NaN without matches.
  [[nodiscard]] double motp_m() const;
};

class ClearMot {
 public:
  // Pairs farther apart than threshold_m never match. Throws std::invalid_argument unless it is
  // finite and > 0.
  explicit ClearMot(double threshold_m = 0.5);

  // One frame. Each object keeps the hypothesis it was last matched to when that hypothesis is
  // present, not yet taken and within the threshold; the rest are matched by least total distance
  // among the assignments with the most pairs within the threshold. A match to another hypothesis
  // than the object's last one is an id switch. Throws std::invalid_argument for a repeated id
  // within `truth` or within `hypotheses`, or a non-finite position.
  void add_frame(std::span<const LabelledPosition> truth, std::span<const LabelledPosition> hypotheses);

  [[nodiscard]] const ClearMotCounts& counts() const { return counts_; }
  [[nodiscard]] double threshold_m() const { return threshold_m_; }

 private:
  struct ObjectHistory {
    std::uint64_t last_hypothesis = 0;
    bool ever_matched = false;
    bool missed_since_match = false;
  };

  double threshold_m_;
  ClearMotCounts counts_;
  std::unordered_map<std::uint64_t, ObjectHistory> history_;
  AssignmentSolver solver_;
  std::vector<int> truth_to_hypothesis_;
  std::vector<char> hypothesis_taken_;
  std::vector<std::size_t> open_truth_;
  std::vector<std::size_t> open_hypotheses_;
  std::vector<double> cost_;
  std::vector<int> assignment_;
};

}  // namespace ugvwatch::tracking
