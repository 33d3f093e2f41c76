// PNG plots of evaluation results drawn with OpenCV: DET curves on log-log axes (as Figs. 7-9 of
// Fotiadis et al. 2013) and reliability diagrams of calibrated probabilities.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/metrics.hpp"

namespace ugvwatch::evaluation {

struct DetSeries {
  std::string label;
  std::vector<DetPoint> points;
};

struct DetPlot {
  std::string title;
  std::vector<DetSeries> series;
  // Axis ranges (both logarithmic); the paper's operating range is FPR 1e-3 .. 1e-1.
  double min_fpr = 1e-3;
  double max_fpr = 1e-1;
  double min_miss = 1e-3;
  double max_miss = 1.0;
  std::string x_label = "false positive rate";  // the x of DetPoint::false_positive_rate
  int width_px = 640;
  int height_px = 480;
};

struct ReliabilitySeries {
  std::string label;
  std::vector<ReliabilityBin> bins;
};

struct ReliabilityPlot {
  std::string title;
  std::vector<ReliabilitySeries> series;
  int width_px = 480;
  int height_px = 480;
};

// Write a PNG (8-bit colour, width_px x height_px). Throw std::invalid_argument for axis ranges that
// are not positive and increasing or a size below 200 x 150 px, std::runtime_error naming the file
// if it cannot be written.
void write_det_plot(const std::filesystem::path& path, const DetPlot& plot);
void write_reliability_plot(const std::filesystem::path& path, const ReliabilityPlot& plot);

}  // namespace ugvwatch::evaluation
