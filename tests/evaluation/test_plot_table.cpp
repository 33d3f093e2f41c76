#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/plot.hpp"
#include "ugvwatch/evaluation/table.hpp"

using ugvwatch::testing::TempDir;

namespace ev = ugvwatch::evaluation;

TEST_CASE("plot: a DET plot is a PNG of the requested size", "[evaluation][plot]") {
  const TempDir dir;
  ev::DetPlot plot;
  plot.title = "test";
  plot.width_px = 500;
  plot.height_px = 360;
  const std::vector<double> scores{0.9, 0.8, 0.4, 0.3, 0.8, 0.6, 0.3, 0.2, 0.1};
  const std::vector<int> labels{1, 1, 1, 1, -1, -1, -1, -1, -1};
  plot.series.push_back({"a", ev::det_curve(scores, labels)});
  plot.series.push_back({"b", {{1.0, 0.001, 0.5}, {0.5, 0.05, 0.01}}});
  const auto path = dir.path() / "det.png";
  ev::write_det_plot(path, plot);
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  REQUIRE_FALSE(img.empty());
  CHECK(img.cols == 500);
  CHECK(img.rows == 360);
  CHECK(img.channels() == 3);
  // Something other than the white background was drawn.
  cv::Mat grey;
  cv::extractChannel(img, grey, 0);
  double lowest = 0;
  cv::minMaxLoc(grey, &lowest);
  CHECK(lowest < 128);
}

TEST_CASE("plot: a reliability diagram is a PNG of the requested size", "[evaluation][plot]") {
  const TempDir dir;
  ev::ReliabilityPlot plot;
  plot.width_px = 300;
  plot.height_px = 320;
  plot.series.push_back(
      {"x", ev::reliability_bins(std::vector<double>{0.1, 0.9}, std::vector<int>{-1, 1}, 5)});
  const auto path = dir.path() / "rel.png";
  ev::write_reliability_plot(path, plot);
  const cv::Mat img = cv::imread(path.string());
  REQUIRE_FALSE(img.empty());
  CHECK(img.cols == 300);
  CHECK(img.rows == 320);
}

TEST_CASE("plot: bad axes, sizes and paths are named errors", "[evaluation][plot]") {
  const TempDir dir;
  ev::DetPlot plot;
  plot.min_fpr = 0.0;
  CHECK_THROWS_AS(ev::write_det_plot(dir.path() / "a.png", plot), std::invalid_argument);
  plot = {};
  plot.width_px = 100;
  CHECK_THROWS_AS(ev::write_det_plot(dir.path() / "a.png", plot), std::invalid_argument);
  CHECK_THROWS_AS(ev::write_det_plot(dir.path() / "missing" / "a.png", ev::DetPlot{}), std::runtime_error);
}

TEST_CASE("table: Markdown and CSV of one table", "[evaluation][table]") {
  ev::Table t;
  t.name = "t";
  t.title = "Title";
  t.columns = {"metric", "a, b"};
  t.rows = {{"Precision", ev::percent(0.97856)}, {"say \"hi\"", "x|y"}};
  t.note = "note";
  CHECK(
      ev::to_markdown(t) ==
      "**Title**\n\n| metric | a, b |\n|---|---:|\n| Precision | 97.86% |\n| say \"hi\" | x\\|y |\n\nnote\n");
  CHECK(ev::to_csv(t) == "metric,\"a, b\"\nPrecision,97.86%\n\"say \"\"hi\"\"\",x|y\n");
  t.rows.push_back({"short"});
  CHECK_THROWS_WITH(ev::to_csv(t), Catch::Contains("row 3 has 1 cells for 2 columns"));
}
