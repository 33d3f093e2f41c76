// ugvwatch calibrate-extrinsic: the laser-to-camera rotation and translation from views of a board
// seen by both sensors (Zhang and Pless 2004), written as the [calibration] keys of the
// configuration.
#include <Eigen/Geometry>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "config_options.hpp"
#include "output_file.hpp"
#include "subcommands.hpp"
#include "ugvwatch/calibration/calibration_toml.hpp"
#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/calibration/extrinsic_calibration.hpp"
#include "ugvwatch/calibration/laser_overlay.hpp"
#include "ugvwatch/calibration/views_file.hpp"

namespace ugvwatch::cli {
namespace {

constexpr const char* program = "ugvwatch calibrate-extrinsic";
constexpr double rad_to_deg = 180.0 / std::numbers::pi;

struct Options {
  std::string views;
  std::string out;
  std::string overlay;
  ConfigOptions config;
};

calibration::Extrinsics extrinsics_of(const config::CalibrationSettings& c) {
  calibration::Extrinsics e;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) e.rotation(r, k) = c.rotation[3 * r + k];
    e.translation(r) = c.translation[r];
  }
  return e;
}

void print_report(const std::vector<calibration::ResolvedView>& views,
                  const calibration::ExtrinsicCalibration& r) {
  std::size_t points = 0;
  for (const auto& v : views) points += v.view.laser_points.size();
  std::printf("views: %zu, laser points on the boards: %zu\n", views.size(), points);
  std::printf("  %-32s %7s %9s %12s %9s %9s\n", "view", "points", "d (m)", "board (px)", "RMS (mm)",
              "mean (mm)");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& v = views[i];
    const std::string board = v.board ? std::to_string(v.board->reprojection_rms_px).substr(0, 6) : "-";
    std::printf("  %-32s %7zu %9.4f %12s %9.2f %9.2f\n", v.view.name.c_str(), v.view.laser_points.size(),
                v.view.plane.distance, board.c_str(), r.views[i].rms_mm, r.views[i].mean_mm);
  }
  std::printf("linear estimate: %s; refined from: %s (%d iterations)\n",
              r.linear_estimate ? "yes" : "no (needs 5 views)", r.start.c_str(), r.iterations);
  std::printf("RMS point-to-plane distance: %.2f mm\n", r.rms_mm);
  const auto& e = r.extrinsics;
  std::printf("rotation (laser -> camera, row-major):\n");
  for (int row = 0; row < 3; ++row)
    std::printf("  %12.9f %12.9f %12.9f\n", e.rotation(row, 0), e.rotation(row, 1), e.rotation(row, 2));
  std::printf("rotation vector (deg): %.4f %.4f %.4f\n", r.rotation_vector.x() * rad_to_deg,
              r.rotation_vector.y() * rad_to_deg, r.rotation_vector.z() * rad_to_deg);
  std::printf("translation (m, camera frame): %.5f %.5f %.5f\n", e.translation.x(), e.translation.y(),
              e.translation.z());
  const Eigen::Vector3d camera = -e.rotation.transpose() * e.translation;
  std::printf("camera centre in the laser frame (m, x forward, y left, z up): %.4f %.4f %.4f\n", camera.x(),
              camera.y(), camera.z());
  std::printf("1-sigma: rotation %.3f %.3f %.3f deg, translation %.1f %.1f %.1f mm (camera axes x y z)\n",
              r.rotation_sigma_deg.x(), r.rotation_sigma_deg.y(), r.rotation_sigma_deg.z(),
              r.translation_sigma_mm.x(), r.translation_sigma_mm.y(), r.translation_sigma_mm.z());
  std::printf("board normals leave their common plane by %.2f deg RMS; condition number %.1f\n",
              r.normal_spread_deg, r.condition_number);
}

void write_overlays(const std::string& dir, const calibration::ViewsFile& file,
                    const std::vector<calibration::ResolvedView>& views,
                    const calibration::ExtrinsicCalibration& r, const calibration::Intrinsics& intrinsics) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& image_path = file.views[i].image;
    if (!image_path) continue;
    const cv::Mat image = cv::imread(image_path->string(), cv::IMREAD_COLOR);
    const auto target = std::filesystem::path(dir) / (image_path->stem().string() + "-laser.png");
    if (image.empty() ||
        !cv::imwrite(target.string(), calibration::draw_laser_points(image, views[i].view.laser_points,
                                                                     r.extrinsics, intrinsics)))
      std::fprintf(stderr, "%s: --overlay: cannot write %s\n", program, target.string().c_str());
  }
}

int run(const Options& o) {
  const auto config = o.config.load(program);
  if (!config) return 2;
  const auto intrinsics = calibration::Intrinsics::from_settings(config->calibration);
  try {
    const auto file = calibration::read_views_file(o.views);
    const auto resolved = calibration::resolve_views(file, intrinsics);
    std::vector<calibration::PlaneView> views;
    for (const auto& v : resolved) views.push_back(v.view);
    calibration::ExtrinsicOptions options;
    options.initial_guess = extrinsics_of(config->calibration);
    const auto result = calibration::calibrate_extrinsic(views, options);
    print_report(resolved, result);
    for (const auto& w : result.warnings) std::fprintf(stderr, "%s: warning: %s\n", program, w.c_str());
    if (!o.overlay.empty()) write_overlays(o.overlay, file, resolved, result, intrinsics);
    const std::string comment = "Laser -> camera extrinsics written by ugvwatch calibrate-extrinsic: " +
                                std::to_string(views.size()) + " views, RMS point-to-plane distance " +
                                std::to_string(result.rms_mm) + " mm.";
    return write_out_file(program, o.out, calibration::extrinsics_toml(result.extrinsics, comment)) ? 0 : 1;
  } catch (const calibration::CalibrationError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

Runner add_calibrate_extrinsic(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub =
      app.add_subcommand("calibrate-extrinsic",
                         "Laser-to-camera rotation and translation from views of a checkerboard seen by "
                         "both sensors, written as the [calibration] keys of the configuration");
  sub->add_option("--views", o->views, "JSON file listing the views (docs/calibration.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "TOML file to write the [calibration] rotation and translation to")
      ->required();
  sub->add_option("--overlay", o->overlay,
                  "directory to write each view's image with its laser points drawn");
  o->config.add_to(*sub);
  sub->footer(
      "The intrinsics come from the configuration's [calibration] (run calibrate-camera first); its "
      "rotation and translation are one of the starting points of the solution.");
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
