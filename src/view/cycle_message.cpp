#include "ugvwatch/view/cycle_message.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "ugvwatch/common/grey_jpeg.hpp"

namespace ugvwatch::view {

namespace {
// A JSON number: fixed decimals, and 0 for what JSON cannot hold (NaN, infinities).
void number(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) v = 0.0;
  fmt::format_to(std::back_inserter(out), "{:.{}f}", v, decimals);
}

void optional_number(std::string& out, const std::optional<double>& v, int decimals) {
  if (v) {
    number(out, *v, decimals);
  } else {
    out += "null";
  }
}

void boolean(std::string& out, bool v) { out += v ? "true" : "false"; }

// Flat [x0,y0,x1,y1,...] in metres, centimetre precision: what a canvas can show.
void points(std::string& out, std::span<const laser::Point2> pts) {
  out += '[';
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) out += ',';
    number(out, pts[i].x, 2);
    out += ',';
    number(out, pts[i].y, 2);
  }
  out += ']';
}

void scan_points(std::string& out, const Scan& scan) {
  out += '[';
  bool first = true;
  for (std::size_t i = 0; i < scan.ranges_mm.size(); ++i) {
    if (!scan.valid_reading(i)) continue;
    const double r = scan.ranges_mm[i] / 1000.0;
    const double a = scan.geometry.bearing_rad(i);
    if (!first) out += ',';
    first = false;
    number(out, r * std::cos(a), 2);  // REP-103: x forward, y to the left
    out += ',';
    number(out, r * std::sin(a), 2);
  }
  out += ']';
}
}  // namespace

void cycle_message(const CycleMessageInput& in, std::string& out) {
  const auto& c = in.cycle;
  out.clear();
  out += R"({"type":"cycle","seq":)";
  if (in.datagram_seq) {
    fmt::format_to(std::back_inserter(out), "{}", *in.datagram_seq);
  } else {
    out += "null";
  }
  fmt::format_to(std::back_inserter(out), R"(,"scan_seq":{},"stamp_ns":{},"alarm":)", c.scan_seq, c.stamp_ns);
  boolean(out, c.alarm);
  out += R"(,"tracking":)";
  boolean(out, in.tracking);
  out += R"(,"fusion":")";
  out += in.detection.fusion;  // "max", "mean" or "bayes": nothing to escape
  out += R"(","points":)";
  if (c.scan != nullptr) {
    scan_points(out, *c.scan);
  } else {
    out += "[]";
  }

  out += R"(,"clusters":[)";
  for (std::size_t i = 0; i < c.clusters.size(); ++i) {
    const auto& k = c.clusters[i];
    if (i) out += ',';
    fmt::format_to(std::back_inserter(out), R"({{"index":{},"x":)", k.index);
    number(out, k.x, 2);
    out += R"(,"y":)";
    number(out, k.y, 2);
    out += R"(,"p_laser":)";
    number(out, k.p_laser, 3);
    out += R"(,"p_camera":)";
    optional_number(out, k.p_camera, 3);
    out += R"(,"p":)";
    number(out, k.p, 3);
    out += R"(,"human":)";
    boolean(out, k.human);
    out += R"(,"points":)";
    if (i < c.detections.size()) {
      points(out, c.detections[i].cluster.points);
    } else {
      out += "[]";
    }
    out += '}';
  }

  out += R"(],"humans":[)";
  for (std::size_t i = 0; i < in.detection.humans.size(); ++i) {
    const auto& h = in.detection.humans[i];
    if (i) out += ',';
    fmt::format_to(std::back_inserter(out), R"({{"id":{},"x":)", h.id);
    number(out, h.x, 2);
    out += R"(,"y":)";
    number(out, h.y, 2);
    out += R"(,"p":)";
    number(out, h.p, 3);
    out += R"(,"p_laser":)";
    number(out, h.p_laser, 3);
    out += R"(,"p_camera":)";
    optional_number(out, h.p_camera, 3);
    if (h.vx && h.vy) {
      out += R"(,"vx":)";
      number(out, *h.vx, 2);
      out += R"(,"vy":)";
      number(out, *h.vy, 2);
    }
    out += R"(,"in_zone":)";
    boolean(out, in.zone.contains(h.x, h.y));
    out += '}';
  }

  out += R"(],"zone":{"x_min":)";
  number(out, in.zone.x_min, 2);
  out += R"(,"x_max":)";
  number(out, in.zone.x_max, 2);
  out += R"(,"y_min":)";
  number(out, in.zone.y_min, 2);
  out += R"(,"y_max":)";
  number(out, in.zone.y_max, 2);
  out += R"(},"frame":)";
  if (c.frame != nullptr) {
    fmt::format_to(std::back_inserter(out), R"({{"seq":{},"width":{},"height":{}}})", c.frame->seq, c.frame->width,
                   c.frame->height);
  } else {
    out += "null";
  }
  out += R"(,"regions":[)";
  bool first = true;
  for (std::size_t i = 0; i < c.regions.size(); ++i) {
    const auto& r = c.regions[i];
    if (!r.classified) continue;
    if (!first) out += ',';
    first = false;
    fmt::format_to(
        std::back_inserter(out),
        R"({{"cluster":{},"x":{},"y":{},"w":{},"h":{},"positive":{},"windows":{},"positive_windows":{},)"
        R"("shown_windows":[)",
        i, r.x, r.y, r.width, r.height, r.positive ? "true" : "false", r.windows, r.positive_windows);
    for (std::size_t k = 0; k < std::min(r.shown_count, r.shown_windows.size()); ++k) {
      const auto& b = r.shown_windows[k];
      fmt::format_to(std::back_inserter(out), "{}[{},{},{},{}]", k ? "," : "", b.x, b.y, b.width, b.height);
    }
    out += "]}";
  }
  out += R"(],"replay":)";
  if (in.replay) {
    out += R"({"paused":)";
    boolean(out, in.replay->paused);
    out += R"(,"speed":)";
    number(out, in.replay->speed, 2);
    out += '}';
  } else {
    out += "null";
  }
  out += '}';
}

std::string base64(const std::uint8_t* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == size) {
    const std::uint32_t v = std::uint32_t{data[i]} << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == size) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string image_message(const Frame& frame, const ImageOptions& options) {
  const cv::Mat pixels(frame.height, frame.width, CV_8UC1, const_cast<std::uint8_t*>(frame.pixels.data()),
                       static_cast<std::size_t>(frame.stride));
  cv::Mat small = pixels;
  if (frame.width > options.max_width) {
    const double scale = static_cast<double>(options.max_width) / frame.width;
    cv::resize(pixels, small, cv::Size(options.max_width, std::max(1, static_cast<int>(frame.height * scale))), 0, 0,
               cv::INTER_AREA);
  }
  const auto jpeg =
      encode_grey_jpeg(small.data, {small.cols, small.rows}, small.step[0], options.jpeg_quality);
  if (!jpeg.ok()) throw std::invalid_argument("view: the frame cannot be shown: " + jpeg.error_text());
  return fmt::format(R"({{"type":"image","frame_seq":{},"width":{},"height":{},"jpeg":"{}"}})", frame.seq,
                     frame.width, frame.height, base64(jpeg->data(), jpeg->size()));
}

}  // namespace ugvwatch::view
