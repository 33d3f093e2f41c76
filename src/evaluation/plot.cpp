#include "ugvwatch/evaluation/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ugvwatch::evaluation {

namespace {

const cv::Scalar kBlack{0, 0, 0};
const cv::Scalar kGridMajor{190, 190, 190};
const cv::Scalar kGridMinor{232, 232, 232};
const cv::Scalar kWhite{255, 255, 255};
// BGR; distinguishable in print and for the common colour-vision deficiencies (Okabe-Ito).
constexpr std::array<std::array<double, 3>, 7> kPalette{{{178, 114, 0},     // blue
                                                         {0, 94, 213},      // vermillion
                                                         {115, 158, 0},     // bluish green
                                                         {167, 121, 204},   // reddish purple
                                                         {0, 159, 230},     // orange
                                                         {233, 180, 86},    // sky blue
                                                         {66, 228, 240}}};  // yellow
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar colour(std::size_t i) {
  const auto& c = kPalette[i % kPalette.size()];
  return {c[0], c[1], c[2]};
}

// The plot area inside the image and the maps from (already transformed) data to pixels.
struct Frame {
  cv::Rect area;
  double x0, x1, y0, y1;  // data range after transformation (log10 for log axes)

  [[nodiscard]] cv::Point2d to_pixel(double x, double y) const {
    return {area.x + (x - x0) / (x1 - x0) * area.width,
            area.y + area.height - (y - y0) / (y1 - y0) * area.height};
  }
};

Frame make_frame(int width, int height, double x0, double x1, double y0, double y1) {
  const int left = 70, right = 16, top = 36, bottom = 52;
  return {cv::Rect(left, top, width - left - right, height - top - bottom), x0, x1, y0, y1};
}

void centred_text(cv::Mat& img, const std::string& text, cv::Point centre, double scale, int thickness = 1) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::putText(img, text, {centre.x - size.width / 2, centre.y + size.height / 2}, kFont, scale, kBlack,
              thickness, cv::LINE_AA);
}

void vertical_text(cv::Mat& img, const std::string& text, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 4, size.width + 4, CV_8UC3, kWhite);
  cv::putText(strip, text, {2, size.height + 1}, kFont, scale, kBlack, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols, rotated.rows);
  if ((target & cv::Rect(0, 0, img.cols, img.rows)) == target) rotated.copyTo(img(target));
}

void frame_labels(cv::Mat& img, const Frame& f, const std::string& title, const std::string& x_label,
                  const std::string& y_label) {
  cv::rectangle(img, f.area, kBlack, 1);
  centred_text(img, title, {img.cols / 2, 16}, 0.5);
  centred_text(img, x_label, {f.area.x + f.area.width / 2, img.rows - 12}, 0.45);
  vertical_text(img, y_label, {14, f.area.y + f.area.height / 2}, 0.45);
}

void draw_polyline(cv::Mat& img, const Frame& f, const std::vector<cv::Point2d>& data, const cv::Scalar& c,
                   int thickness) {
  const cv::Rect clip(f.area.x, f.area.y, f.area.width + 1, f.area.height + 1);
  for (std::size_t i = 1; i < data.size(); ++i) {
    cv::Point a = f.to_pixel(data[i - 1].x, data[i - 1].y);
    cv::Point b = f.to_pixel(data[i].x, data[i].y);
    if (cv::clipLine(clip, a, b)) cv::line(img, a, b, c, thickness, cv::LINE_AA);
  }
}

enum class Corner { top_right, bottom_right };

// Where curves seldom go: DET curves run from top left to bottom right, reliability curves along
// the diagonal or above it (over-cautious) more often than far below it.
void legend(cv::Mat& img, const Frame& f, const std::vector<std::string>& labels, Corner corner) {
  if (labels.empty()) return;
  int width = 0;
  for (const auto& l : labels) {
    int baseline = 0;
    width = std::max(width, cv::getTextSize(l, kFont, 0.42, 1, &baseline).width);
  }
  const int row = 18;
  const cv::Size box(width + 40, static_cast<int>(labels.size()) * row + 8);
  const cv::Point origin =
      corner == Corner::top_right
          ? cv::Point(f.area.x + f.area.width - box.width - 8, f.area.y + 8)
          : cv::Point(f.area.x + f.area.width - box.width - 8, f.area.y + f.area.height - box.height - 8);
  cv::rectangle(img, cv::Rect(origin, box), kWhite, cv::FILLED);
  cv::rectangle(img, cv::Rect(origin, box), kBlack, 1);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int y = origin.y + 4 + static_cast<int>(i) * row + row / 2;
    cv::line(img, {origin.x + 6, y}, {origin.x + 28, y}, colour(i), 2, cv::LINE_AA);
    cv::putText(img, labels[i], {origin.x + 34, y + 5}, kFont, 0.42, kBlack, 1, cv::LINE_AA);
  }
}

std::string decade_label(int exponent) {
  if (exponent == 0) return "1";
  return fmt::format("1e{}", exponent);
}

void check_size(int width, int height) {
  if (width < 200 || height < 150) {
    throw std::invalid_argument(fmt::format("plot: size {} x {} px is below 200 x 150", width, height));
  }
}

void write_png(const std::filesystem::path& path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), img, {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path.string() + ": cannot write PNG");
}

// Log-axis grid: major lines at decades, minor at 2..9 times a decade.
void log_grid(cv::Mat& img, const Frame& f, bool vertical, double lo, double hi) {
  for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= static_cast<int>(std::ceil(std::log10(hi)));
       ++e) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      const double lv = std::log10(v);
      const cv::Scalar& c = m == 1 ? kGridMajor : kGridMinor;
      if (vertical) {
        const cv::Point p = f.to_pixel(lv, f.y0);
        cv::line(img, {p.x, f.area.y}, {p.x, f.area.y + f.area.height}, c, 1);
        if (m == 1) centred_text(img, decade_label(e), {p.x, f.area.y + f.area.height + 12}, 0.4);
      } else {
        const cv::Point p = f.to_pixel(f.x0, lv);
        cv::line(img, {f.area.x, p.y}, {f.area.x + f.area.width, p.y}, c, 1);
        if (m == 1) {
          int baseline = 0;
          const std::string label = decade_label(e);
          const cv::Size size = cv::getTextSize(label, kFont, 0.4, 1, &baseline);
          cv::putText(img, label, {f.area.x - size.width - 5, p.y + size.height / 2}, kFont, 0.4, kBlack, 1,
                      cv::LINE_AA);
        }
      }
    }
  }
}

}  // namespace

void write_det_plot(const std::filesystem::path& path, const DetPlot& plot) {
  check_size(plot.width_px, plot.height_px);
  if (!(plot.min_fpr > 0 && plot.min_fpr < plot.max_fpr && plot.min_miss > 0 &&
        plot.min_miss < plot.max_miss)) {
    throw std::invalid_argument("DET plot: axis ranges must be positive and increasing");
  }
  cv::Mat img(plot.height_px, plot.width_px, CV_8UC3, kWhite);
  const Frame f = make_frame(plot.width_px, plot.height_px, std::log10(plot.min_fpr),
                             std::log10(plot.max_fpr), std::log10(plot.min_miss), std::log10(plot.max_miss));
  log_grid(img, f, true, plot.min_fpr, plot.max_fpr);
  log_grid(img, f, false, plot.min_miss, plot.max_miss);
  // Rates of 0 have no logarithm; they are drawn far beyond the axis so that clipping puts the
  // curve's segment onto the edge where it leaves the plot.
  const auto log_rate = [](double r) { return std::log10(std::max(r, 1e-9)); };
  std::vector<std::string> labels;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    std::vector<cv::Point2d> data;
    data.reserve(plot.series[s].points.size());
    for (const DetPoint& p : plot.series[s].points)
      data.emplace_back(log_rate(p.false_positive_rate), log_rate(p.miss_rate));
    draw_polyline(img, f, data, colour(s), 2);
    labels.push_back(plot.series[s].label);
  }
  frame_labels(img, f, plot.title, plot.x_label, "miss rate");
  legend(img, f, labels, Corner::top_right);
  write_png(path, img);
}

void write_reliability_plot(const std::filesystem::path& path, const ReliabilityPlot& plot) {
  check_size(plot.width_px, plot.height_px);
  cv::Mat img(plot.height_px, plot.width_px, CV_8UC3, kWhite);
  const Frame f = make_frame(plot.width_px, plot.height_px, 0.0, 1.0, 0.0, 1.0);
  for (int i = 0; i <= 10; ++i) {
    const double v = i / 10.0;
    const cv::Point px = f.to_pixel(v, 0.0);
    const cv::Point py = f.to_pixel(0.0, v);
    cv::line(img, {px.x, f.area.y}, {px.x, f.area.y + f.area.height}, i % 5 == 0 ? kGridMajor : kGridMinor,
             1);
    cv::line(img, {f.area.x, py.y}, {f.area.x + f.area.width, py.y}, i % 5 == 0 ? kGridMajor : kGridMinor, 1);
    if (i % 2 == 0) {
      const std::string label = fmt::format("{:.1f}", v);
      centred_text(img, label, {px.x, f.area.y + f.area.height + 12}, 0.4);
      int baseline = 0;
      const cv::Size size = cv::getTextSize(label, kFont, 0.4, 1, &baseline);
      cv::putText(img, label, {f.area.x - size.width - 5, py.y + size.height / 2}, kFont, 0.4, kBlack, 1,
                  cv::LINE_AA);
    }
  }
  draw_polyline(img, f, {{0.0, 0.0}, {1.0, 1.0}}, kGridMajor, 1);  // perfect calibration
  std::vector<std::string> labels;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    std::vector<cv::Point2d> data;
    for (const ReliabilityBin& b : plot.series[s].bins) {
      if (b.count > 0) data.emplace_back(b.mean_predicted, b.observed_frequency);
    }
    draw_polyline(img, f, data, colour(s), 2);
    for (const auto& d : data) cv::circle(img, f.to_pixel(d.x, d.y), 3, colour(s), cv::FILLED, cv::LINE_AA);
    labels.push_back(plot.series[s].label);
  }
  frame_labels(img, f, plot.title, "predicted probability", "observed frequency of humans");
  legend(img, f, labels, Corner::bottom_right);
  write_png(path, img);
}

}  // namespace ugvwatch::evaluation
