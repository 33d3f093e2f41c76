// Real AdaBoost (Friedman, Hastie, Tibshirani 2000; Algorithm 1 of Fotiadis et al. 2013) with small
// decision trees as weak learners. Labels are +1 (human) and -1 (not human), as in the paper.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ugvwatch/laser/feature_matrix.hpp"
#include "ugvwatch/laser/features.hpp"

namespace ugvwatch::laser {

// A node of a weak learner: a split (feature >= 0) sends x[feature] <= threshold to `left`, else
// to `right`; a leaf (feature == -1) outputs `value`.
struct TreeNode {
  std::int32_t feature = -1;
  double threshold = 0.0;
  std::int32_t left = -1;
  std::int32_t right = -1;
  double value = 0.0;

  [[nodiscard]] bool is_leaf() const { return feature < 0; }
  friend bool operator==(const TreeNode&, const TreeNode&) = default;
};

// A small decision tree; node 0 is the root.
class WeakLearner {
 public:
  WeakLearner() = default;
  // Throws std::invalid_argument unless `nodes` is a tree: every node reached exactly once from
  // node 0, children after their parent, finite thresholds and values.
  explicit WeakLearner(std::vector<TreeNode> nodes);

  [[nodiscard]] double evaluate(std::span<const double> features) const {
    std::size_t n = 0;
    while (!nodes_[n].is_leaf()) {
      const TreeNode& node = nodes_[n];
      n = static_cast<std::size_t>(
          features[static_cast<std::size_t>(node.feature)] <= node.threshold ? node.left : node.right);
    }
    return nodes_[n].value;
  }
  [[nodiscard]] const std::vector<TreeNode>& nodes() const { return nodes_; }
  [[nodiscard]] std::size_t split_count() const;
  void add_used_features(FeatureMask& mask) const;

  friend bool operator==(const WeakLearner&, const WeakLearner&) = default;

 private:
  void renumber_in_preorder();

  std::vector<TreeNode> nodes_{TreeNode{}};
};

// The strong classifier H(s) = sum_t h_t(s); sign(H) is the class.
//
// Scoring walks a copy of the trees laid out for it: every node of every tree in one array, each
// tree in preorder (a split's left child is the next node), 16 bytes a node. The shipped model's
// hundreds of trees then share cache lines instead of each living in an allocation of its own, and
// score_rows() runs each tree over all of a scan's clusters while it is in cache. The sums are
// taken in the learners' order either way, so both give the same bits as the trees themselves.
class BoostedClassifier {
 public:
  BoostedClassifier() = default;
  explicit BoostedClassifier(std::vector<WeakLearner> learners);

  // features.size() must cover every used feature.
  [[nodiscard]] double score(std::span<const double> features) const {
    double sum = 0.0;
    for (const auto root : roots_) sum += walk(root, features.data());
    return sum;
  }
  // score() of `count` rows of `stride` features each, the first at rows[0], into out[0..count).
  void score_rows(std::span<const double> rows, std::size_t stride, std::size_t count,
                  std::span<double> out) const;

  [[nodiscard]] const std::vector<WeakLearner>& learners() const { return learners_; }
  [[nodiscard]] FeatureMask used_features() const;

  friend bool operator==(const BoostedClassifier& a, const BoostedClassifier& b) {
    return a.learners_ == b.learners_;
  }

 private:
  // A split (feature >= 0): x[feature] <= value goes to the next node, else to `right`. A leaf
  // (feature < 0) outputs `value`.
  struct FlatNode {
    double value;
    std::int32_t feature;
    std::int32_t right;
  };
  [[nodiscard]] double walk(std::uint32_t node, const double* features) const {
    const FlatNode* n = &flat_[node];
    while (n->feature >= 0)
      n = features[n->feature] <= n->value ? n + 1 : &flat_[static_cast<std::size_t>(n->right)];
    return n->value;
  }

  std::vector<WeakLearner> learners_;
  std::vector<FlatNode> flat_;
  std::vector<std::uint32_t> roots_;  // of each learner, in flat_
};

struct BoostingParams {
  std::size_t rounds = 20;  // T, the paper's value
  // Splits per weak learner: the paper's "two-split decision tree" is 2 (3 leaves); 1 gives
  // decision stumps. The tree grows best-first: each split goes to the leaf where it lowers the
  // Real AdaBoost normaliser Z most.
  std::size_t splits_per_learner = 2;
  // Leaf outputs are 0.5 ln((W+ + eps) / (W- + eps)) with eps = this / N (weights sum to 1), so a
  // pure leaf gives a large but finite output.
  double leaf_epsilon_per_sample = 0.5;
};

// Throws std::invalid_argument naming the first parameter out of range.
void validate(const BoostingParams& params);

// Trains on the rows of `samples` with labels[i] in {+1, -1}. Throws std::invalid_argument on a
// size mismatch, a label other than +-1, a non-finite feature (naming row and column), or a
// training set without both classes.
[[nodiscard]] BoostedClassifier train_real_adaboost(const FeatureMatrix& samples, std::span<const int> labels,
                                                    const BoostingParams& params = {});

}  // namespace ugvwatch::laser
