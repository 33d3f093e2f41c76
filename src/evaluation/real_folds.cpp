#include "ugvwatch/evaluation/real_folds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ugvwatch/laser/training.hpp"

namespace ugvwatch::evaluation {

namespace {

// Every k-th simulated sample, so that the subset spans all runs evenly and is the same every time.
LaserDataset combined(const LaserDataset& simulated, const LaserDataset& real, double sim_per_real) {
  LaserDataset out;
  const double wanted = sim_per_real * static_cast<double>(real.size());
  if (wanted >= 1.0 && simulated.size() > 0) {
    const double step = std::max(1.0, static_cast<double>(simulated.size()) / wanted);
    for (double x = 0.0; x < static_cast<double>(simulated.size()); x += step) {
      const auto i = static_cast<std::size_t>(x);
      out.add(simulated.basis(i), simulated.distance_m(i), simulated.context(i), simulated.labels()[i],
              simulated.origins()[i]);
    }
  }
  out.append(real, 1u << 20);  // runs of the real part apart from the simulated ones
  return out;
}

RecipeScore score_recipe(const RealTrainingRecipe& recipe, const ScanLevelScores& pooled, double target) {
  RecipeScore s;
  s.recipe = recipe;
  s.threshold = pooled.threshold_for_false_rate(target);
  s.found = pooled.found(s.threshold);
  s.false_per_scan = pooled.false_per_scan(s.threshold);
  return s;
}

// Leave-one-block-out over `blocks`, every recipe: the held-out scores pooled per recipe.
std::vector<RecipeScore> cross_validate(const RealFoldsPlan& plan, const std::vector<std::size_t>& blocks,
                                        std::optional<std::size_t> outer, const ProgressFn& progress) {
  // `blocks` are the ones this cross-validation may see; the outer one, if any, is not among them.
  std::vector<RecipeScore> out;
  for (const auto& recipe : plan.recipes) {
    ScanLevelScores pooled;
    for (const std::size_t held : blocks) {
      std::vector<std::size_t> excluded{held};
      if (outer) excluded.push_back(*outer);
      const LaserDataset real = real_training_set(*plan.corpus, BlockFilter::all_but(excluded), 0);
      const auto model = train_recipe(*plan.simulated, real, recipe, plan.feature_set, plan.seed);
      pooled.append(score_corpus(*plan.corpus, BlockFilter::just(held), model));
    }
    out.push_back(score_recipe(recipe, pooled, plan.target_false_per_scan));
    if (progress) {
      progress(fmt::format("{}{}: found {:.3f} at {:.3f} false humans per scan (threshold {:.3f})",
                           outer ? fmt::format("outer fold {}: ", *outer) : std::string("all blocks: "),
                           recipe.name(), out.back().found, out.back().false_per_scan, out.back().threshold));
    }
  }
  return out;
}

const RecipeScore& best(const std::vector<RecipeScore>& scores) {
  // Most legs found at the target false rate; ties go to the earlier (smaller) recipe.
  return *std::max_element(scores.begin(), scores.end(), [](const RecipeScore& a, const RecipeScore& b) {
    return a.found < b.found - 1e-12;
  });
}

}  // namespace

std::string RealTrainingRecipe::name() const {
  return fmt::format("sim {:g}:1, T = {}, {} splits", sim_per_real, rounds, splits);
}

RealTrainingRecipe paper_recipe() {
  return {1.0, 20, 2};
}

laser::Model train_recipe(const LaserDataset& simulated, const LaserDataset& real,
                          const RealTrainingRecipe& recipe, laser::FeatureSet set, std::uint64_t seed) {
  const LaserDataset data = combined(simulated, real, recipe.sim_per_real);
  laser::TrainingParams params;
  params.feature_set = set;
  params.boosting.rounds = recipe.rounds;
  params.boosting.splits_per_learner = recipe.splits;
  params.seed = seed;
  return laser::train_model(data.features(set), data.labels(), params);
}

HeldOutTotals held_out_totals(const RealFoldsResult& result) {
  HeldOutTotals t;
  for (const auto& b : result.outer) {
    t.legs += b.scores.leg_best.size();
    t.empty_scans += b.scores.empty_scans;
    t.found += b.scores.legs_found(b.threshold);
    t.false_humans += b.scores.false_humans(b.threshold);
    t.paper_found += b.paper_scores.legs_found(b.paper_threshold);
    t.paper_false_humans += b.paper_scores.false_humans(b.paper_threshold);
  }
  return t;
}

ScanLevelScores RealFoldsResult::pooled() const {
  ScanLevelScores out;
  for (const auto& b : outer) out.append(b.scores);
  return out;
}

ScanLevelScores RealFoldsResult::pooled_paper() const {
  ScanLevelScores out;
  for (const auto& b : outer) out.append(b.paper_scores);
  return out;
}

RealFoldsResult run_real_folds(const RealFoldsPlan& plan, const ProgressFn& progress) {
  if (plan.simulated == nullptr || plan.corpus == nullptr || plan.recipes.empty())
    throw std::invalid_argument("real folds: a plan needs simulated data, a real corpus and recipes");
  if (plan.corpus->blocks < 3)
    throw std::invalid_argument("real folds: need at least 3 time blocks (an outer and two inner folds)");
  RealFoldsResult result;
  // The paper's recipe is always a candidate, so that it is compared at its own operating point.
  RealFoldsPlan with_paper = plan;
  if (std::find(with_paper.recipes.begin(), with_paper.recipes.end(), paper_recipe()) ==
      with_paper.recipes.end())
    with_paper.recipes.push_back(paper_recipe());
  const auto paper_of = [](const std::vector<RecipeScore>& scores) {
    return std::find_if(scores.begin(), scores.end(),
                        [](const RecipeScore& r) { return r.recipe == paper_recipe(); })
        ->threshold;
  };
  std::vector<std::size_t> all(plan.corpus->blocks);
  for (std::size_t b = 0; b < all.size(); ++b) all[b] = b;

  for (const std::size_t k : all) {
    HeldOutBlock held;
    held.block = k;
    std::vector<std::size_t> inner;
    for (const std::size_t b : all)
      if (b != k) inner.push_back(b);
    held.inner = cross_validate(with_paper, inner, k, progress);
    const RecipeScore& chosen = best(held.inner);
    held.chosen = chosen.recipe;
    held.threshold = chosen.threshold;
    const LaserDataset real = real_training_set(*plan.corpus, BlockFilter::all_but({k}), 0);
    const auto model = train_recipe(*plan.simulated, real, held.chosen, plan.feature_set, plan.seed);
    held.scores = score_corpus(*plan.corpus, BlockFilter::just(k), model);
    const auto paper = train_recipe(*plan.simulated, real, paper_recipe(), plan.feature_set, plan.seed);
    held.paper_scores = score_corpus(*plan.corpus, BlockFilter::just(k), paper);
    held.paper_threshold = paper_of(held.inner);
    if (progress) {
      progress(
          fmt::format("outer fold {}: chose {} at threshold {:.3f}: held out, found {:.3f}, {:.3f} false "
                      "humans per scan",
                      k, held.chosen.name(), held.threshold, held.found(), held.false_per_scan()));
    }
    result.outer.push_back(std::move(held));
  }
  result.all_blocks = cross_validate(with_paper, all, std::nullopt, progress);
  const RecipeScore& chosen = best(result.all_blocks);
  result.chosen = chosen.recipe;
  result.threshold = chosen.threshold;
  return result;
}

}  // namespace ugvwatch::evaluation
