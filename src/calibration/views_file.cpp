#include "ugvwatch/calibration/views_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/replay/laser_replay.hpp"

namespace ugvwatch::calibration {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Reading one JSON object with errors that say where: "views.json: views[2].select.range_m: ...".
class Reader {
 public:
  Reader(const fs::path& file, const fs::path& base) : file_(file), base_(base) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw CalibrationError(file_.string() + ": " + where + ": " + what);
  }

  void only_keys(const json& object, const std::string& where,
                 std::initializer_list<const char*> keys) const {
    if (!object.is_object()) fail(where, "expected an object");
    const std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& [key, value] : object.items()) {
      if (!allowed.contains(key)) {
        std::string names;
        for (const char* k : keys) names += (names.empty() ? "" : ", ") + std::string(k);
        fail(where, "unknown key \"" + key + "\" (known: " + names + ")");
      }
    }
  }

  [[nodiscard]] double number(const json& value, const std::string& where) const {
    if (!value.is_number()) fail(where, "expected a number, got " + value.dump());
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(where, "not finite");
    return v;
  }

  [[nodiscard]] std::string string(const json& value, const std::string& where) const {
    if (!value.is_string() || value.get<std::string>().empty())
      fail(where, "expected a non-empty string, got " + value.dump());
    return value.get<std::string>();
  }

  [[nodiscard]] fs::path path(const json& value, const std::string& where) const {
    const fs::path p = string(value, where);
    return p.is_absolute() ? p : base_ / p;
  }

  [[nodiscard]] std::vector<double> numbers(const json& value, const std::string& where,
                                            std::size_t count) const {
    if (!value.is_array() || value.size() != count)
      fail(where, fmt::format("expected an array of {} numbers, got {}", count, value.dump()));
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(value[i], fmt::format("{}[{}]", where, i)));
    return out;
  }

  [[nodiscard]] std::uint64_t index(const json& value, const std::string& where) const {
    if (!value.is_number_integer() || value.get<std::int64_t>() < 0)
      fail(where, "expected a scan index (an integer >= 0), got " + value.dump());
    return value.get<std::uint64_t>();
  }

 private:
  fs::path file_;
  fs::path base_;
};

Checkerboard read_board(const Reader& r, const json& object) {
  r.only_keys(object, "board", {"inner_corners", "square_m"});
  if (!object.contains("inner_corners") || !object.contains("square_m"))
    r.fail("board", "needs \"inner_corners\" (e.g. \"8x6\") and \"square_m\"");
  Checkerboard board;
  try {
    board.inner_corners = parse_inner_corners(r.string(object["inner_corners"], "board.inner_corners"));
    board.square_m = r.number(object["square_m"], "board.square_m");
    validate(board);
  } catch (const CalibrationError& e) {
    if (std::string_view(e.what()).starts_with(std::string_view("board"))) r.fail("board", e.what());
    throw;
  }
  return board;
}

ScanWindow read_window(const Reader& r, const json& object, const std::string& where) {
  r.only_keys(object, where, {"bearing_deg", "range_m"});
  if (!object.contains("bearing_deg")) r.fail(where, "needs \"bearing_deg\": [min, max]");
  ScanWindow w;
  const auto bearing = r.numbers(object["bearing_deg"], where + ".bearing_deg", 2);
  w.bearing_min_deg = bearing[0];
  w.bearing_max_deg = bearing[1];
  if (object.contains("range_m")) {
    const auto range = r.numbers(object["range_m"], where + ".range_m", 2);
    w.range_min_m = range[0];
    w.range_max_m = range[1];
  }
  try {
    validate(w);
  } catch (const CalibrationError& e) {
    r.fail(where, e.what());
  }
  return w;
}

Plane read_plane(const Reader& r, const json& object, const std::string& where) {
  r.only_keys(object, where, {"normal", "distance"});
  if (!object.contains("normal") || !object.contains("distance"))
    r.fail(where, "needs \"normal\": [x, y, z] and \"distance\" (camera frame, m)");
  const auto n = r.numbers(object["normal"], where + ".normal", 3);
  const Eigen::Vector3d normal(n[0], n[1], n[2]);
  const double norm = normal.norm();
  if (!(norm > 1e-9)) r.fail(where + ".normal", "is zero");
  // n . x = d describes the same plane for any scale of (n, d); keep n unit and d >= 0.
  Plane plane{normal / norm, r.number(object["distance"], where + ".distance") / norm};
  if (plane.distance < 0.0) {
    plane.normal = -plane.normal;
    plane.distance = -plane.distance;
  }
  if (!(plane.distance > 0.0)) r.fail(where + ".distance", "the plane passes through the camera centre");
  return plane;
}

ViewSpec read_view(const Reader& r, const json& object, std::size_t i) {
  const std::string where = fmt::format("views[{}]", i);
  r.only_keys(object, where,
              {"name", "image", "plane", "laser_points", "scip_dump", "recording", "scans", "select"});
  ViewSpec view;
  if (object.contains("image") == object.contains("plane"))
    r.fail(where, "needs exactly one of \"image\" (a board image) and \"plane\" (the board plane)");
  if (object.contains("image")) view.image = r.path(object["image"], where + ".image");
  if (object.contains("plane")) view.plane = read_plane(r, object["plane"], where + ".plane");
  view.name = object.contains("name") ? r.string(object["name"], where + ".name")
              : view.image            ? fmt::format("view {} ({})", i + 1, view.image->filename().string())
                                      : fmt::format("view {}", i + 1);

  const int sources = int(object.contains("laser_points")) + int(object.contains("scip_dump")) +
                      int(object.contains("recording"));
  if (sources != 1) r.fail(where, "needs exactly one of \"laser_points\", \"scip_dump\" and \"recording\"");
  if (object.contains("laser_points")) {
    const auto& points = object["laser_points"];
    if (!points.is_array()) r.fail(where + ".laser_points", "expected an array of [x, y] points (m)");
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto xy = r.numbers(points[k], fmt::format("{}.laser_points[{}]", where, k), 2);
      view.laser_points.emplace_back(xy[0], xy[1]);
    }
    if (object.contains("select") || object.contains("scans"))
      r.fail(where, "\"select\" and \"scans\" apply to scans, not to \"laser_points\"");
    return view;
  }
  if (!object.contains("select"))
    r.fail(where,
           "needs \"select\": {\"bearing_deg\": [min, max], \"range_m\": [min, max]}, the window "
           "around the board");
  view.select = read_window(r, object["select"], where + ".select");
  if (object.contains("scip_dump")) {
    view.scip_dump = r.path(object["scip_dump"], where + ".scip_dump");
    if (object.contains("scans"))
      r.fail(where + ".scans", "applies to a recording; a scip_dump file is used whole");
    return view;
  }
  view.recording = r.path(object["recording"], where + ".recording");
  if (!object.contains("scans"))
    r.fail(where, "needs \"scans\": an index or [first, last] of the recording's scans");
  const auto& scans = object["scans"];
  if (scans.is_array()) {
    if (scans.size() != 2) r.fail(where + ".scans", "expected [first, last]");
    view.scans = {r.index(scans[0], where + ".scans[0]"), r.index(scans[1], where + ".scans[1]")};
    if (view.scans.first > view.scans.last) r.fail(where + ".scans", "first is after last");
  } else {
    const auto index = r.index(scans, where + ".scans");
    view.scans = {index, index};
  }
  return view;
}

std::vector<Scan> read_scip_dump(const fs::path& file, const ViewsFile& views) {
  std::ifstream in(file);
  if (!in) throw CalibrationError(file.string() + ": cannot be read");
  std::vector<Scan> scans;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto where = fmt::format("{}:{}", file.string(), number);
    json object;
    try {
      object = json::parse(line);
    } catch (const json::parse_error& e) {
      throw CalibrationError(where + ": not a JSON line: " + e.what());
    }
    if (!object.is_object() || !object.contains("start") || !object.contains("end") ||
        !object.contains("ranges_mm") || !object["start"].is_number_integer() ||
        !object["end"].is_number_integer() || !object["ranges_mm"].is_array())
      throw CalibrationError(where + ": expected a scip-dump line with \"start\", \"end\" and \"ranges_mm\"");
    const auto start = object["start"].get<std::int64_t>();
    const auto end = object["end"].get<std::int64_t>();
    const auto& ranges = object["ranges_mm"];
    if (start < 0 || end < start || static_cast<std::int64_t>(ranges.size()) != end - start + 1)
      throw CalibrationError(fmt::format("{}: {} ranges for steps {}..{}", where, ranges.size(), start, end));
    Scan scan;
    scan.geometry = scip_dump_geometry(static_cast<int>(start), views.front_step, views.steps_per_turn);
    for (const auto& r : ranges) {
      if (!r.is_number_unsigned()) throw CalibrationError(where + ": ranges_mm holds " + r.dump());
      scan.ranges_mm.push_back(r.get<std::uint32_t>());
    }
    scans.push_back(std::move(scan));
  }
  if (scans.empty()) throw CalibrationError(file.string() + ": holds no scan");
  return scans;
}

void recording_points(const ViewSpec& view, std::vector<Eigen::Vector2d>& out) {
  auto replay = replay::LaserReplay::open(*view.recording);
  if (!replay) throw CalibrationError(view.name + ": " + replay.error().message);
  std::uint64_t index = 0;
  for (; index <= view.scans.last; ++index) {
    const Scan* scan = replay->next_scan();
    if (scan == nullptr) break;
    if (index >= view.scans.first) select_points(*scan, *view.select, out);
  }
  if (index <= view.scans.last)
    throw CalibrationError(fmt::format("{}: {} holds {} scans; scans {}..{} were asked for", view.name,
                                       view.recording->string(), index, view.scans.first, view.scans.last));
}

std::string window_text(const ScanWindow& w) {
  return fmt::format("bearing [{}, {}] deg, range [{}, {}] m", w.bearing_min_deg, w.bearing_max_deg,
                     w.range_min_m, w.range_max_m);
}

}  // namespace

ViewsFile read_views_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw CalibrationError(file.string() + ": cannot be read");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    throw CalibrationError(file.string() + ": not valid JSON: " + e.what());
  }
  const Reader r(file, file.parent_path());
  r.only_keys(root, "top level", {"board", "scip_dump_geometry", "views"});
  ViewsFile views;
  if (root.contains("board")) views.board = read_board(r, root["board"]);
  if (root.contains("scip_dump_geometry")) {
    const auto& g = root["scip_dump_geometry"];
    r.only_keys(g, "scip_dump_geometry", {"front_step", "steps_per_turn"});
    if (!g.contains("front_step") || !g.contains("steps_per_turn") || !g["front_step"].is_number_integer() ||
        !g["steps_per_turn"].is_number_integer() || g["steps_per_turn"].get<int>() <= 0)
      r.fail("scip_dump_geometry", "needs integers \"front_step\" and \"steps_per_turn\" (> 0)");
    views.front_step = g["front_step"].get<int>();
    views.steps_per_turn = g["steps_per_turn"].get<int>();
  }
  if (!root.contains("views") || !root["views"].is_array() || root["views"].empty())
    r.fail("views", "needs a non-empty array of views");
  for (std::size_t i = 0; i < root["views"].size(); ++i) {
    views.views.push_back(read_view(r, root["views"][i], i));
    if (views.views.back().image && !views.board)
      r.fail(fmt::format("views[{}].image", i), "an image needs the top-level \"board\"");
  }
  return views;
}

std::vector<ResolvedView> resolve_views(const ViewsFile& views, const Intrinsics& intrinsics) {
  std::vector<ResolvedView> out;
  for (const auto& spec : views.views) {
    ResolvedView resolved;
    resolved.view.name = spec.name;
    if (spec.image) {
      const cv::Mat grey = cv::imread(spec.image->string(), cv::IMREAD_GRAYSCALE);
      if (grey.empty())
        throw CalibrationError(spec.name + ": " + spec.image->string() + " cannot be read as an image");
      resolved.board = observe_board(grey, *views.board, intrinsics);
      if (!resolved.board)
        throw CalibrationError(fmt::format("{}: the {}x{} board is not found in {}", spec.name,
                                           views.board->inner_corners.width,
                                           views.board->inner_corners.height, spec.image->string()));
      resolved.view.plane = resolved.board->plane;
    } else {
      resolved.view.plane = *spec.plane;
    }
    if (!spec.laser_points.empty() || (!spec.scip_dump && !spec.recording)) {
      resolved.view.laser_points = spec.laser_points;
    } else if (spec.scip_dump) {
      for (const auto& scan : read_scip_dump(*spec.scip_dump, views))
        select_points(scan, *spec.select, resolved.view.laser_points);
    } else {
      recording_points(spec, resolved.view.laser_points);
    }
    if (resolved.view.laser_points.empty() && spec.select)
      throw CalibrationError(spec.name + ": no valid laser reading lies in the window " +
                             window_text(*spec.select));
    out.push_back(std::move(resolved));
  }
  return out;
}

}  // namespace ugvwatch::calibration
