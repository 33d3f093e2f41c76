// ugvwatch calibrate-camera: camera intrinsics and distortion from checkerboard images, written as
// the [calibration] keys of the configuration.
#include <cstdio>
#include <iostream>
#include <memory>

#include "output_file.hpp"
#include "subcommands.hpp"
#include "ugvwatch/calibration/calibration_toml.hpp"
#include "ugvwatch/calibration/camera_calibration.hpp"
#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/calibration/image_list.hpp"

namespace ugvwatch::cli {
namespace {

constexpr const char* program = "ugvwatch calibrate-camera";

struct Options {
  std::vector<std::string> images;
  std::string board;
  double square_m = 0.0;
  std::string out;
  bool fix_k3 = false;
  std::size_t min_boards = 3;
};

void print_report(const calibration::CameraCalibration& r, const calibration::Checkerboard& board,
                  std::size_t image_count) {
  std::printf("images: %zu of %dx%d px; board: %dx%d inner corners, %.4g m squares\n", image_count,
              r.image_size.width, r.image_size.height, board.inner_corners.width, board.inner_corners.height,
              board.square_m);
  std::printf("board found in %zu images, not found in %zu\n", r.per_image.size(), r.board_not_found.size());
  for (const auto& path : r.board_not_found) std::printf("  not found: %s\n", path.string().c_str());
  std::printf("RMS reprojection error: %.4f px\n", r.rms_px);
  std::printf("per image RMS reprojection error:\n");
  for (const auto& e : r.per_image) std::printf("  %8.4f px  %s\n", e.rms_px, e.image.string().c_str());
  const auto& k = r.intrinsics;
  const auto& s = r.standard_deviations;
  std::printf("parameter          value   std dev\n");
  const std::pair<const char*, std::pair<double, double>> rows[] = {
      {"fx (px)", {k.fx, s.fx}}, {"fy (px)", {k.fy, s.fy}}, {"cx (px)", {k.cx, s.cx}},
      {"cy (px)", {k.cy, s.cy}}, {"k1", {k.k1, s.k1}},      {"k2", {k.k2, s.k2}},
      {"k3", {k.k3, s.k3}},      {"p1", {k.p1, s.p1}},      {"p2", {k.p2, s.p2}}};
  for (const auto& [name, value] : rows)
    std::printf("  %-8s %12.6f %9.6f\n", name, value.first, value.second);
}

void print_warnings(const calibration::CameraCalibration& r) {
  if (r.per_image.size() < 10)
    std::fprintf(stderr,
                 "%s: warning: only %zu boards; 10 or more, across the whole image, give stable results\n",
                 program, r.per_image.size());
  if (r.rms_px > 1.0)
    std::fprintf(
        stderr,
        "%s: warning: RMS reprojection error %.2f px is high: check the board size, focus and motion "
        "blur, and drop the worst images\n",
        program, r.rms_px);
}

int run(const Options& o) {
  calibration::Checkerboard board;
  try {
    board.inner_corners = calibration::parse_inner_corners(o.board);
    board.square_m = o.square_m;
    calibration::validate(board);
  } catch (const calibration::CalibrationError& e) {
    std::cerr << program << ": --board/--square: " << e.what() << "\n";
    return 2;
  }
  try {
    const auto images = calibration::expand_image_arguments(o.images);
    calibration::CameraCalibrationOptions options;
    options.fix_k3 = o.fix_k3;
    options.min_boards = o.min_boards;
    const auto result = calibration::calibrate_camera(images, board, options);
    print_report(result, board, images.size());
    print_warnings(result);
    const std::string comment =
        "Camera intrinsics written by ugvwatch calibrate-camera: " + std::to_string(result.per_image.size()) +
        " views of a " + std::to_string(board.inner_corners.width) + "x" +
        std::to_string(board.inner_corners.height) + " board, RMS reprojection error " +
        std::to_string(result.rms_px) + " px.\nFor images of " + std::to_string(result.image_size.width) +
        "x" + std::to_string(result.image_size.height) + " px: camera.width and camera.height must match.";
    return write_out_file(program, o.out, calibration::intrinsics_toml(result.intrinsics, comment)) ? 0 : 1;
  } catch (const calibration::CalibrationError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

Runner add_calibrate_camera(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub =
      app.add_subcommand("calibrate-camera",
                         "Camera intrinsics and lens distortion from checkerboard images, written as the "
                         "[calibration] keys of the configuration");
  sub->add_option("--images", o->images, "image files, directories of images, or glob patterns (quoted)")
      ->required();
  sub->add_option("--board", o->board, "inner corners of the board, COLSxROWS (e.g. 9x6)")->required();
  sub->add_option("--square", o->square_m, "side of one board square, metres")
      ->required()
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", o->out, "TOML file to write the [calibration] intrinsics to")->required();
  sub->add_flag("--fix-k3", o->fix_k3, "keep k3 = 0 (advisable with few views or a narrow lens)");
  sub->add_option("--min-boards", o->min_boards, "fewest images with the board found")
      ->check(CLI::Range(3, 1000))
      ->capture_default_str();
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
