#include "ugvwatch/tracking/clear_mot.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace ugvwatch::tracking {

namespace {

void check_frame(std::span<const LabelledPosition> items, const char* what) {
  std::unordered_set<std::uint64_t> seen;
  for (const LabelledPosition& item : items) {
    if (!std::isfinite(item.x_m) || !std::isfinite(item.y_m)) {
      throw std::invalid_argument(std::string("CLEAR-MOT: ") + what + " " + std::to_string(item.id) +
                                  " has a non-finite position");
    }
    if (!seen.insert(item.id).second) {
      throw std::invalid_argument(std::string("CLEAR-MOT: ") + what + " id " + std::to_string(item.id) +
                                  " appears twice in one frame");
    }
  }
}

double distance(const LabelledPosition& a, const LabelledPosition& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

}  // namespace

double ClearMotCounts::mota() const {
  if (ground_truth == 0) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 -
         static_cast<double>(misses + false_positives + id_switches) / static_cast<double>(ground_truth);
}

double ClearMotCounts::motp_m() const {
  if (matches == 0) return std::numeric_limits<double>::quiet_NaN();
  return total_distance_m / static_cast<double>(matches);
}

ClearMot::ClearMot(double threshold_m) : threshold_m_(threshold_m) {
  if (!std::isfinite(threshold_m) || threshold_m <= 0.0) {
    throw std::invalid_argument("CLEAR-MOT: the distance threshold must be finite and > 0, got " +
                                std::to_string(threshold_m));
  }
}

void ClearMot::add_frame(std::span<const LabelledPosition> truth,
                         std::span<const LabelledPosition> hypotheses) {
  check_frame(truth, "object");
  check_frame(hypotheses, "hypothesis");
  ++counts_.frames;
  counts_.ground_truth += truth.size();
  counts_.hypotheses += hypotheses.size();
  truth_to_hypothesis_.assign(truth.size(), kUnassigned);
  hypothesis_taken_.assign(hypotheses.size(), 0);

  // Correspondences that still hold are kept, so a tracker is not charged a switch because another
  // hypothesis happens to come slightly nearer.
  for (std::size_t o = 0; o < truth.size(); ++o) {
    const auto known = history_.find(truth[o].id);
    if (known == history_.end() || !known->second.ever_matched) continue;
    for (std::size_t h = 0; h < hypotheses.size(); ++h) {
      if (hypothesis_taken_[h] || hypotheses[h].id != known->second.last_hypothesis) continue;
      if (distance(truth[o], hypotheses[h]) <= threshold_m_) {
        truth_to_hypothesis_[o] = static_cast<int>(h);
        hypothesis_taken_[h] = 1;
      }
      break;
    }
  }

  open_truth_.clear();
  open_hypotheses_.clear();
  for (std::size_t o = 0; o < truth.size(); ++o) {
    if (truth_to_hypothesis_[o] == kUnassigned) open_truth_.push_back(o);
  }
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    if (!hypothesis_taken_[h]) open_hypotheses_.push_back(h);
  }
  cost_.assign(open_truth_.size() * open_hypotheses_.size(), kForbidden);
  for (std::size_t r = 0; r < open_truth_.size(); ++r) {
    for (std::size_t c = 0; c < open_hypotheses_.size(); ++c) {
      const double d = distance(truth[open_truth_[r]], hypotheses[open_hypotheses_[c]]);
      if (d <= threshold_m_) cost_[r * open_hypotheses_.size() + c] = d;
    }
  }
  solver_.solve(cost_, open_truth_.size(), open_hypotheses_.size(), assignment_);
  for (std::size_t r = 0; r < open_truth_.size(); ++r) {
    if (assignment_[r] == kUnassigned) continue;
    const std::size_t h = open_hypotheses_[static_cast<std::size_t>(assignment_[r])];
    truth_to_hypothesis_[open_truth_[r]] = static_cast<int>(h);
    hypothesis_taken_[h] = 1;
  }

  for (std::size_t o = 0; o < truth.size(); ++o) {
    ObjectHistory& history = history_[truth[o].id];
    if (truth_to_hypothesis_[o] == kUnassigned) {
      ++counts_.misses;
      if (history.ever_matched) history.missed_since_match = true;
      continue;
    }
    const LabelledPosition& hypothesis = hypotheses[static_cast<std::size_t>(truth_to_hypothesis_[o])];
    ++counts_.matches;
    counts_.total_distance_m += distance(truth[o], hypothesis);
    if (history.ever_matched && history.last_hypothesis != hypothesis.id) ++counts_.id_switches;
    if (history.missed_since_match) ++counts_.fragmentations;
    history.ever_matched = true;
    history.missed_since_match = false;
    history.last_hypothesis = hypothesis.id;
  }
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    if (!hypothesis_taken_[h]) ++counts_.false_positives;
  }
}

}  // namespace ugvwatch::tracking
