#include "ugvwatch/calibration/calibration_toml.hpp"

#include <cmath>

#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/common/number_text.hpp"

namespace ugvwatch::calibration {
namespace {

std::string comment_lines(std::string_view comment) {
  std::string text;
  while (!comment.empty()) {
    const auto end = comment.find('\n');
    const auto line = comment.substr(0, end);
    text += line.empty() ? "#\n" : "# " + std::string(line) + "\n";
    if (end == std::string_view::npos) break;
    comment.remove_prefix(end + 1);
  }
  return text;
}

}  // namespace

std::string toml_float(double value) {
  if (!std::isfinite(value)) throw CalibrationError("a calibration result is not finite: nothing is written");
  if (value == 0.0) value = 0.0;  // no "-0.0"
  std::string text = shortest_text(value);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

std::string intrinsics_toml(const Intrinsics& in, std::string_view comment) {
  std::string text = comment_lines(comment);
  text += "[calibration]\n";
  text += "fx = " + toml_float(in.fx) + "\n";
  text += "fy = " + toml_float(in.fy) + "\n";
  text += "cx = " + toml_float(in.cx) + "\n";
  text += "cy = " + toml_float(in.cy) + "\n";
  text += "k1 = " + toml_float(in.k1) + "\n";
  text += "k2 = " + toml_float(in.k2) + "\n";
  text += "k3 = " + toml_float(in.k3) + "\n";
  text += "p1 = " + toml_float(in.p1) + "\n";
  text += "p2 = " + toml_float(in.p2) + "\n";
  return text;
}

std::string extrinsics_toml(const Extrinsics& e, std::string_view comment) {
  std::string text = comment_lines(comment);
  text += "[calibration]\n";
  text += "rotation = [";
  for (int row = 0; row < 3; ++row) {
    if (row > 0) text += ",\n            ";
    for (int col = 0; col < 3; ++col) text += (col > 0 ? ", " : "") + toml_float(e.rotation(row, col));
  }
  text += "]\n";
  text += "translation = [" + toml_float(e.translation.x()) + ", " + toml_float(e.translation.y()) + ", " +
          toml_float(e.translation.z()) + "]\n";
  return text;
}

}  // namespace ugvwatch::calibration
