#include "ugvwatch/evaluation/real_folds_report.hpp"

#include <fmt/format.h>

#include "ugvwatch/evaluation/plot.hpp"

namespace ugvwatch::evaluation {

namespace {

std::string count_of(const ScanLevelScores& s, double threshold) {
  return fmt::format("{:.3f} ({}/{})", s.found(threshold), s.legs_found(threshold), s.leg_best.size());
}

std::string false_of(const ScanLevelScores& s, double threshold) {
  return fmt::format("{:.3f} ({} in {} scans)", s.false_per_scan(threshold), s.false_humans(threshold),
                     s.empty_scans);
}

}  // namespace

Table real_folds_table(const RealFoldsResult& result, double target) {
  Table t;
  t.name = "real_folds";
  t.title = "Real recordings, held-out time blocks (nested folds; through the daemon's measure)";
  t.columns = {"held-out block",
               "recipe (inner folds)",
               "threshold",
               "legs found",
               "false humans per empty-room scan",
               "paper recipe: threshold",
               "legs found",
               "false per scan"};
  for (const auto& b : result.outer) {
    t.rows.push_back({std::to_string(b.block + 1), b.chosen.name(), fmt::format("{:.3f}", b.threshold),
                      count_of(b.scores, b.threshold), false_of(b.scores, b.threshold),
                      fmt::format("{:.3f}", b.paper_threshold), count_of(b.paper_scores, b.paper_threshold),
                      false_of(b.paper_scores, b.paper_threshold)});
  }
  // Overall: every block scored by the model that did not see it, at its own fold's threshold.
  const auto all = held_out_totals(result);
  const auto ratio = [](std::size_t a, std::size_t b) {
    return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  const auto legs = all.legs, found = all.found, scans = all.empty_scans, falses = all.false_humans,
             paper_found = all.paper_found, paper_false = all.paper_false_humans;
  t.rows.push_back({"all", "", "", fmt::format("{:.3f} ({}/{})", ratio(found, legs), found, legs),
                    fmt::format("{:.3f} ({} in {} scans)", ratio(falses, scans), falses, scans), "",
                    fmt::format("{:.3f} ({}/{})", ratio(paper_found, legs), paper_found, legs),
                    fmt::format("{:.3f} ({} in {} scans)", ratio(paper_false, scans), paper_false, scans)});
  t.note = fmt::format(
      "Each block is a contiguous stretch of time of every real recording; the model of a row never saw its "
      "block "
      "(nor any scan of it). The recipe and the threshold were chosen on inner folds over the other blocks "
      "only: the "
      "lowest threshold at which the pooled inner held-out scores give at most {:.3f} false humans per "
      "empty-room "
      "scan, and among recipes the one that then finds most legs; the paper's recipe (T = 20, two-split "
      "trees, "
      "simulated and real clusters 1:1) at its own threshold chosen the same way. A leg counts as found when "
      "a cluster with P_laser "
      ">= threshold has its centroid within {:.1f} m of it (a reported human in the datagrams). Shipped "
      "model: {} at "
      "threshold {:.3f}, chosen the same way over all blocks.",
      target, kFoundRadiusM, result.chosen.name(), result.threshold);
  return t;
}

Table real_recipes_table(const RealFoldsResult& result, double target) {
  Table t;
  t.name = "real_recipes";
  t.title = "Training recipes, leave-one-block-out over all real blocks";
  t.columns = {"recipe", "threshold", "legs found", "false humans per empty-room scan"};
  for (const auto& r : result.all_blocks) {
    t.rows.push_back({r.recipe.name(), fmt::format("{:.3f}", r.threshold), fmt::format("{:.3f}", r.found),
                      fmt::format("{:.3f}", r.false_per_scan)});
  }
  t.note = fmt::format(
      "sim R:1: R simulated clusters per real training cluster (evenly spaced over the simulated runs); T: "
      "boosting "
      "rounds; splits per tree. Each threshold is the lowest giving at most {:.3f} false humans per scan on "
      "the "
      "pooled held-out blocks.",
      target);
  return t;
}

DetPlot false_humans_det_plot(std::string title) {
  DetPlot plot;
  plot.title = std::move(title);
  plot.x_label = "false humans per empty-room scan";
  plot.min_fpr = 1e-3;
  plot.max_fpr = 10.0;
  plot.min_miss = 1e-2;
  plot.max_miss = 1.0;
  return plot;
}

void write_real_det_plot(const std::filesystem::path& path, const RealFoldsResult& result) {
  DetPlot plot = false_humans_det_plot("Real recordings, held-out time blocks");
  plot.series.push_back({"recipes chosen on inner folds", result.pooled().det()});
  plot.series.push_back({"paper recipe (" + paper_recipe().name() + ")", result.pooled_paper().det()});
  write_det_plot(path, plot);
}

}  // namespace ugvwatch::evaluation
