// Real AdaBoost after Friedman, Hastie and Tibshirani (2000). Each round grows a small tree on the
// weighted samples, choosing splits that minimise Z = sum over leaves of 2 sqrt(W+ W-) (Schapire and
// Singer 1999): Z is the weight sum after the update, so this greedily minimises the exponential
// loss. Leaves output half the log-odds of their weighted class mass.
#include "ugvwatch/laser/boosting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ugvwatch::laser {
namespace {

constexpr std::size_t kMaxSplitsPerLearner = 16;

// Every feature's sample order, sorted once: the split search then walks each feature's values in
// order and only accumulates weights, O(N F) per tree level instead of sorting every round.
class PresortedFeatures {
 public:
  explicit PresortedFeatures(const FeatureMatrix& samples)
      : rows_(samples.rows()), order_(samples.rows() * samples.cols()), values_(order_.size()) {
    std::vector<std::uint32_t> idx(rows_);
    for (std::size_t f = 0; f < samples.cols(); ++f) {
      std::iota(idx.begin(), idx.end(), std::uint32_t{0});
      std::stable_sort(idx.begin(), idx.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return samples(a, f) < samples(b, f); });
      for (std::size_t k = 0; k < rows_; ++k) {
        order_[f * rows_ + k] = idx[k];
        values_[f * rows_ + k] = samples(idx[k], f);
      }
    }
  }
  [[nodiscard]] std::span<const std::uint32_t> order(std::size_t f) const {
    return {order_.data() + f * rows_, rows_};
  }
  [[nodiscard]] std::span<const double> values(std::size_t f) const {
    return {values_.data() + f * rows_, rows_};
  }

 private:
  std::size_t rows_;
  std::vector<std::uint32_t> order_;
  std::vector<double> values_;
};

struct SampleState {
  double weight = 0.0;
  std::int32_t leaf = 0;  // node of the tree being grown
  bool positive = false;
};

struct LeafStats {
  double positive = 0.0;
  double negative = 0.0;
};

struct SplitCandidate {
  double gain = 0.0;  // reduction of sqrt(W+ W-) summed over the leaf's children
  std::size_t feature = 0;
  double threshold = 0.0;
  bool valid = false;
};

// A threshold t with low <= t < high, so x <= t sends `low` left and `high` right.
double threshold_between(double low, double high) {
  const double mid = low + 0.5 * (high - low);
  return mid < high ? mid : low;
}

class TreeGrower {
 public:
  TreeGrower(const FeatureMatrix& samples, const PresortedFeatures& sorted, std::vector<SampleState>& state,
             double epsilon)
      : samples_(samples), sorted_(sorted), state_(state), epsilon_(epsilon) {}

  WeakLearner grow(std::size_t max_splits) {
    nodes_.assign(1, TreeNode{});
    stats_.assign(1, LeafStats{});
    best_.assign(1, SplitCandidate{});
    for (SampleState& s : state_) {
      s.leaf = 0;
      (s.positive ? stats_[0].positive : stats_[0].negative) += s.weight;
    }
    std::vector<std::size_t> pending{0};
    for (std::size_t split = 0; split < max_splits; ++split) {
      find_best_splits(pending);
      std::size_t chosen = 0;
      double chosen_gain = 0.0;
      for (std::size_t node = 0; node < nodes_.size(); ++node) {
        if (nodes_[node].is_leaf() && best_[node].valid && best_[node].gain > chosen_gain) {
          chosen = node;
          chosen_gain = best_[node].gain;
        }
      }
      if (chosen_gain <= kMinGain) break;
      pending = apply_split(chosen);
    }
    for (std::size_t node = 0; node < nodes_.size(); ++node) {
      if (nodes_[node].is_leaf()) {
        nodes_[node].value =
            0.5 * std::log((stats_[node].positive + epsilon_) / (stats_[node].negative + epsilon_));
      }
    }
    return WeakLearner(nodes_);
  }

  // Output of the tree just grown for sample i (its leaf is known, no feature lookup needed).
  [[nodiscard]] double output_of(std::size_t i) const {
    return nodes_[static_cast<std::size_t>(state_[i].leaf)].value;
  }

 private:
  static constexpr double kMinGain = 1e-15;

  struct Accumulator {
    double positive = 0.0;
    double negative = 0.0;
    double previous = 0.0;
    bool any = false;
  };

  void find_best_splits(const std::vector<std::size_t>& leaves) {
    std::vector<std::ptrdiff_t> slot_of(nodes_.size(), -1);
    for (std::size_t s = 0; s < leaves.size(); ++s) slot_of[leaves[s]] = static_cast<std::ptrdiff_t>(s);
    std::vector<Accumulator> acc(leaves.size());
    std::vector<double> current(leaves.size());
    for (std::size_t s = 0; s < leaves.size(); ++s) {
      const LeafStats& st = stats_[leaves[s]];
      current[s] = std::sqrt(st.positive * st.negative);
    }
    for (std::size_t f = 0; f < samples_.cols(); ++f) {
      std::fill(acc.begin(), acc.end(), Accumulator{});
      const auto order = sorted_.order(f);
      const auto values = sorted_.values(f);
      for (std::size_t k = 0; k < order.size(); ++k) {
        const SampleState& sample = state_[order[k]];
        const std::ptrdiff_t slot = slot_of[static_cast<std::size_t>(sample.leaf)];
        if (slot < 0) continue;
        Accumulator& a = acc[static_cast<std::size_t>(slot)];
        const double v = values[k];
        if (a.any && v > a.previous) {
          const std::size_t leaf = leaves[static_cast<std::size_t>(slot)];
          const LeafStats& total = stats_[leaf];
          const double z =
              std::sqrt(a.positive * a.negative) + std::sqrt(std::max(0.0, total.positive - a.positive) *
                                                             std::max(0.0, total.negative - a.negative));
          const double gain = current[static_cast<std::size_t>(slot)] - z;
          SplitCandidate& best = best_[leaf];
          if (!best.valid || gain > best.gain) best = {gain, f, threshold_between(a.previous, v), true};
        }
        (sample.positive ? a.positive : a.negative) += sample.weight;
        a.previous = v;
        a.any = true;
      }
    }
  }

  std::vector<std::size_t> apply_split(std::size_t node) {
    const SplitCandidate split = best_[node];
    const auto left = static_cast<std::int32_t>(nodes_.size());
    const auto right = left + 1;
    nodes_[node].feature = static_cast<std::int32_t>(split.feature);
    nodes_[node].threshold = split.threshold;
    nodes_[node].left = left;
    nodes_[node].right = right;
    nodes_.resize(nodes_.size() + 2);
    stats_.resize(nodes_.size());
    best_.resize(nodes_.size());
    const auto parent = static_cast<std::int32_t>(node);
    for (std::size_t i = 0; i < state_.size(); ++i) {
      SampleState& s = state_[i];
      if (s.leaf != parent) continue;
      s.leaf = samples_(i, split.feature) <= split.threshold ? left : right;
      LeafStats& st = stats_[static_cast<std::size_t>(s.leaf)];
      (s.positive ? st.positive : st.negative) += s.weight;
    }
    return {static_cast<std::size_t>(left), static_cast<std::size_t>(right)};
  }

  const FeatureMatrix& samples_;
  const PresortedFeatures& sorted_;
  std::vector<SampleState>& state_;
  double epsilon_;
  std::vector<TreeNode> nodes_;
  std::vector<LeafStats> stats_;
  std::vector<SplitCandidate> best_;
};

void check_training_data(const FeatureMatrix& samples, std::span<const int> labels) {
  if (samples.rows() != labels.size()) {
    throw std::invalid_argument("training data: " + std::to_string(samples.rows()) + " samples but " +
                                std::to_string(labels.size()) + " labels");
  }
  if (samples.cols() == 0) throw std::invalid_argument("training data: samples have no features");
  if (samples.rows() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("training data: too many samples");
  }
  bool has_positive = false;
  bool has_negative = false;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 1 && labels[i] != -1) {
      throw std::invalid_argument("training data: label of sample " + std::to_string(i) + " is " +
                                  std::to_string(labels[i]) + ", expected +1 or -1");
    }
    (labels[i] == 1 ? has_positive : has_negative) = true;
    for (std::size_t f = 0; f < samples.cols(); ++f) {
      if (!std::isfinite(samples(i, f))) {
        throw std::invalid_argument("training data: feature " + std::to_string(f) + " of sample " +
                                    std::to_string(i) + " is not finite");
      }
    }
  }
  if (!has_positive || !has_negative) {
    throw std::invalid_argument(std::string("training data: no ") + (has_positive ? "negative" : "positive") +
                                " samples");
  }
}

}  // namespace

WeakLearner::WeakLearner(std::vector<TreeNode> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.empty()) throw std::invalid_argument("weak learner: no nodes");
  std::vector<int> parents(nodes_.size(), 0);
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    TreeNode& node = nodes_[n];
    const std::string where = "weak learner node " + std::to_string(n) + ": ";
    if (node.is_leaf()) {
      if (!std::isfinite(node.value)) throw std::invalid_argument(where + "leaf value is not finite");
      node = TreeNode{-1, 0.0, -1, -1, node.value};
      continue;
    }
    if (!std::isfinite(node.threshold)) throw std::invalid_argument(where + "threshold is not finite");
    const auto size = static_cast<std::int32_t>(nodes_.size());
    for (const std::int32_t child : {node.left, node.right}) {
      if (child <= static_cast<std::int32_t>(n) || child >= size) {
        throw std::invalid_argument(where + "child " + std::to_string(child) +
                                    " must come after it and exist");
      }
      ++parents[static_cast<std::size_t>(child)];
    }
    node.value = 0.0;
  }
  if (parents[0] != 0) throw std::invalid_argument("weak learner: the root has a parent");
  for (std::size_t n = 1; n < nodes_.size(); ++n) {
    if (parents[n] != 1) {
      throw std::invalid_argument("weak learner node " + std::to_string(n) + ": reached " +
                                  std::to_string(parents[n]) + " times, expected once");
    }
  }
  renumber_in_preorder();
}

// One tree has one node order (the order the model file writes), so equal trees compare equal
// however they were built.
void WeakLearner::renumber_in_preorder() {
  std::vector<TreeNode> ordered;
  ordered.reserve(nodes_.size());
  struct Pending {
    std::size_t old_index;
    std::ptrdiff_t parent;  // in `ordered`, -1 for the root
    bool is_left;
  };
  std::vector<Pending> stack{{0, -1, false}};
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    const auto index = static_cast<std::int32_t>(ordered.size());
    if (p.parent >= 0) {
      TreeNode& parent = ordered[static_cast<std::size_t>(p.parent)];
      (p.is_left ? parent.left : parent.right) = index;
    }
    const TreeNode& node = nodes_[p.old_index];
    ordered.push_back(node);
    if (!node.is_leaf()) {
      stack.push_back({static_cast<std::size_t>(node.right), index, false});
      stack.push_back({static_cast<std::size_t>(node.left), index, true});
    }
  }
  nodes_ = std::move(ordered);
}

std::size_t WeakLearner::split_count() const {
  return static_cast<std::size_t>(
      std::count_if(nodes_.begin(), nodes_.end(), [](const TreeNode& n) { return !n.is_leaf(); }));
}

void WeakLearner::add_used_features(FeatureMask& mask) const {
  for (const TreeNode& n : nodes_) {
    if (!n.is_leaf()) mask.set(static_cast<std::size_t>(n.feature));
  }
}

BoostedClassifier::BoostedClassifier(std::vector<WeakLearner> learners) : learners_(std::move(learners)) {
  std::size_t total = 0;
  for (const auto& learner : learners_) total += learner.nodes().size();
  flat_.reserve(total);
  roots_.reserve(learners_.size());
  for (const auto& learner : learners_) {
    const auto& nodes = learner.nodes();
    roots_.push_back(static_cast<std::uint32_t>(flat_.size()));
    // Preorder with an explicit stack: a node, its left subtree, then its right subtree, whose
    // first node's index the split learns when it is reached.
    struct Pending {
      std::int32_t node;
      std::int32_t parent;  // the flat split whose right child this is; -1 for the root and left children
    };
    std::vector<Pending> stack{{0, -1}};
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      if (parent >= 0)
        flat_[static_cast<std::size_t>(parent)].right = static_cast<std::int32_t>(flat_.size());
      const TreeNode& node = nodes[static_cast<std::size_t>(index)];
      const auto here = static_cast<std::int32_t>(flat_.size());
      if (node.is_leaf()) {
        flat_.push_back({node.value, -1, -1});
        continue;
      }
      flat_.push_back({node.threshold, node.feature, -1});
      stack.push_back({node.right, here});  // after the whole left subtree
      stack.push_back({node.left, -1});     // next: directly after its parent
    }
  }
}

void BoostedClassifier::score_rows(std::span<const double> rows, std::size_t stride, std::size_t count,
                                   std::span<double> out) const {
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(count), 0.0);
  for (const auto root : roots_) {
    for (std::size_t r = 0; r < count; ++r) out[r] += walk(root, rows.data() + r * stride);
  }
}

FeatureMask BoostedClassifier::used_features() const {
  FeatureMask mask;
  for (const auto& learner : learners_) learner.add_used_features(mask);
  return mask;
}

void validate(const BoostingParams& params) {
  if (params.rounds < 1) throw std::invalid_argument("boosting parameter rounds must be >= 1");
  if (params.splits_per_learner < 1 || params.splits_per_learner > kMaxSplitsPerLearner) {
    throw std::invalid_argument("boosting parameter splits_per_learner must be in 1.." +
                                std::to_string(kMaxSplitsPerLearner));
  }
  if (!std::isfinite(params.leaf_epsilon_per_sample) || params.leaf_epsilon_per_sample <= 0.0) {
    throw std::invalid_argument("boosting parameter leaf_epsilon_per_sample must be finite and > 0");
  }
}

BoostedClassifier train_real_adaboost(const FeatureMatrix& samples, std::span<const int> labels,
                                      const BoostingParams& params) {
  validate(params);
  check_training_data(samples, labels);
  const std::size_t n = samples.rows();
  const PresortedFeatures sorted(samples);
  std::vector<SampleState> state(n);
  for (std::size_t i = 0; i < n; ++i) state[i] = {1.0 / static_cast<double>(n), 0, labels[i] == 1};

  TreeGrower grower(samples, sorted, state, params.leaf_epsilon_per_sample / static_cast<double>(n));
  std::vector<WeakLearner> learners;
  learners.reserve(params.rounds);
  for (std::size_t t = 0; t < params.rounds; ++t) {
    learners.push_back(grower.grow(params.splits_per_learner));
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double margin = (state[i].positive ? 1.0 : -1.0) * grower.output_of(i);
      state[i].weight *= std::exp(-margin);
      total += state[i].weight;
    }
    for (SampleState& s : state) s.weight /= total;
  }
  return BoostedClassifier(std::move(learners));
}

}  // namespace ugvwatch::laser
