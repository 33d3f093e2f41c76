// The input of `ugvwatch calibrate-extrinsic`: a JSON file listing the board and, per view, where
// the camera's board plane comes from (an image, or the plane itself) and where the laser's board
// points come from (the points, a `ugvwatch scip-dump` file or scans of a recording, with a
// selection window). docs/calibration.md documents the format.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ugvwatch/calibration/board_plane.hpp"
#include "ugvwatch/calibration/extrinsic_calibration.hpp"
#include "ugvwatch/calibration/scan_selection.hpp"

namespace ugvwatch::calibration {

struct ScanRange {
  std::uint64_t first = 0;  // scan index in the recording, from 0
  std::uint64_t last = 0;   // inclusive
};

struct ViewSpec {
  std::string name;
  // The camera side: exactly one of the two.
  std::optional<std::filesystem::path> image;
  std::optional<Plane> plane;
  // The laser side: exactly one of the three; the scan sources need `select`.
  std::vector<Eigen::Vector2d> laser_points;
  std::optional<std::filesystem::path> scip_dump;  // every line (scan) of the file is used
  std::optional<std::filesystem::path> recording;
  ScanRange scans;  // of `recording`
  std::optional<ScanWindow> select;
};

struct ViewsFile {
  std::optional<Checkerboard> board;  // required when a view has an image
  int front_step = 540;               // geometry of scip-dump scans (UTM-30LX-EW)
  int steps_per_turn = 1440;
  std::vector<ViewSpec> views;
};

// Parses the file; relative paths are taken relative to the file's directory. Throws
// CalibrationError naming the file and the JSON location of what is missing or wrong.
[[nodiscard]] ViewsFile read_views_file(const std::filesystem::path& file);

struct ResolvedView {
  PlaneView view;
  std::optional<BoardObservation> board;  // when the plane came from an image
};

// Reads the images and scans the views name. Throws CalibrationError naming the view and file
// when an image cannot be read, the board is not found in it, or no laser point lies in a window.
[[nodiscard]] std::vector<ResolvedView> resolve_views(const ViewsFile& views, const Intrinsics& intrinsics);

}  // namespace ugvwatch::calibration
