// Training on the simulator and the real development recordings, and an evaluation of it that
// cannot fool itself (docs/evaluation.md, "Real scans: folds by time"): every real recording is
// cut into contiguous time blocks; outer fold k holds out block k of every recording, and every
// choice (how much simulated data, how many rounds, how deep the trees, which threshold) is made on
// inner folds over the other blocks only. The figures reported are those of the held-out blocks,
// measured as the daemon's datagrams would show them (real_corpus.hpp: legs found within 0.5 m,
// false humans per empty-room scan).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/laser_dataset.hpp"
#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/evaluation/real_corpus.hpp"
#include "ugvwatch/laser/boosting.hpp"
#include "ugvwatch/laser/model.hpp"

namespace ugvwatch::evaluation {

// One way to train: how many simulated clusters per real one, and the boosting's capacity.
struct RealTrainingRecipe {
  double sim_per_real = 1.0;  // simulated samples kept per real training sample (0: real only)
  std::size_t rounds = 20;
  std::size_t splits = 2;
  [[nodiscard]] std::string name() const;
  friend bool operator==(const RealTrainingRecipe&, const RealTrainingRecipe&) = default;
};

// The paper's configuration (T = 20, two-split trees) on the same data: kept reproducible.
[[nodiscard]] RealTrainingRecipe paper_recipe();

// Deterministic: the simulated samples kept are an evenly spaced subset, the rest as train_model.
[[nodiscard]] laser::Model train_recipe(const LaserDataset& simulated, const LaserDataset& real,
                                        const RealTrainingRecipe& recipe, laser::FeatureSet set,
                                        std::uint64_t seed);

struct RealFoldsPlan {
  const LaserDataset* simulated = nullptr;
  const RealCorpus* corpus = nullptr;
  std::vector<RealTrainingRecipe> recipes;  // the paper's is added when missing
  double target_false_per_scan = 0.05;      // the operating point chosen on inner folds
  laser::FeatureSet feature_set = laser::FeatureSet::proposed;
  std::uint64_t seed = 1;
};

struct RecipeScore {
  RealTrainingRecipe recipe;
  double threshold = 1.0;  // lowest threshold meeting the target false rate on the pooled inner folds
  double found = 0.0;      // legs found there at that threshold
  double false_per_scan = 0.0;
};

struct HeldOutBlock {
  std::size_t block = 0;
  std::vector<RecipeScore> inner;  // every recipe, on the inner folds of this outer fold
  RealTrainingRecipe chosen;
  double threshold = 1.0;        // chosen on the inner folds
  ScanLevelScores scores;        // the held-out block, scored by the model trained on all other blocks
  ScanLevelScores paper_scores;  // the same block, paper recipe (for comparison)
  double paper_threshold = 1.0;  // the paper recipe's own, chosen on the same inner folds
  [[nodiscard]] double found() const { return scores.found(threshold); }
  [[nodiscard]] double false_per_scan() const { return scores.false_per_scan(threshold); }
};

struct RealFoldsResult {
  std::vector<HeldOutBlock> outer;
  // Over all blocks (every block held out once): the recipe and threshold for the shipped model,
  // chosen exactly as each outer fold chose its own.
  std::vector<RecipeScore> all_blocks;
  RealTrainingRecipe chosen;
  double threshold = 1.0;
  [[nodiscard]] ScanLevelScores pooled() const;        // the held-out blocks together
  [[nodiscard]] ScanLevelScores pooled_paper() const;  // the same, paper recipe
};

// Every block scored by the model that did not see it, each at its own fold's threshold, summed;
// and the paper recipe's the same way.
struct HeldOutTotals {
  std::size_t legs = 0, found = 0, empty_scans = 0, false_humans = 0;
  std::size_t paper_found = 0, paper_false_humans = 0;
  [[nodiscard]] double found_share() const { return legs ? static_cast<double>(found) / static_cast<double>(legs) : 0.0; }
  [[nodiscard]] double false_per_scan() const {
    return empty_scans ? static_cast<double>(false_humans) / static_cast<double>(empty_scans) : 0.0;
  }
};
[[nodiscard]] HeldOutTotals held_out_totals(const RealFoldsResult& result);

// Throws std::invalid_argument for a plan without data or recipes, or a corpus of fewer than 3 blocks.
[[nodiscard]] RealFoldsResult run_real_folds(const RealFoldsPlan& plan, const ProgressFn& progress = {});

}  // namespace ugvwatch::evaluation
