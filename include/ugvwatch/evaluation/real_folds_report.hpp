// Tables and the DET plot of the run/time folds on real recordings (real_folds.hpp), as
// `ugvwatch eval` and `ugvwatch train-laser --real-folds` print them and docs/evaluation.md shows.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/plot.hpp"
#include "ugvwatch/evaluation/real_folds.hpp"
#include "ugvwatch/evaluation/table.hpp"

namespace ugvwatch::evaluation {

// Per held-out block and overall: the recipe and threshold the inner folds chose, legs found and
// false humans per empty-room scan; the paper's recipe beside it at the same threshold.
[[nodiscard]] Table real_folds_table(const RealFoldsResult& result, double target_false_per_scan);
// Every recipe on the inner folds over all blocks (the choice of the shipped model).
[[nodiscard]] Table real_recipes_table(const RealFoldsResult& result, double target_false_per_scan);
// Empty axes for miss rate against false humans per empty-room scan (log-log, 1e-3 .. 10 by 1e-2 .. 1),
// the DET of every held-out comparison of real blocks.
[[nodiscard]] DetPlot false_humans_det_plot(std::string title);
// Miss rate against false humans per scan, log-log, pooled over the held-out blocks.
void write_real_det_plot(const std::filesystem::path& path, const RealFoldsResult& result);

}  // namespace ugvwatch::evaluation
