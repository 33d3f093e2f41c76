#include "ugvwatch/calibration/extrinsic_calibration.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ugvwatch/calibration/error.hpp"

namespace ugvwatch::calibration {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr double rad_to_deg = 180.0 / std::numbers::pi;

Eigen::Vector3d in_scan_plane(const Eigen::Vector2d& p) {
  return {p.x(), p.y(), 0.0};
}

std::size_t point_count(std::span<const PlaneView> views) {
  std::size_t n = 0;
  for (const auto& v : views) n += v.laser_points.size();
  return n;
}

double sum_of_squares(const Extrinsics& e, std::span<const PlaneView> views) {
  double sum = 0.0;
  for (const auto& v : views)
    for (const auto& p : v.laser_points) {
      const double r = plane_residual(e, v.plane, p);
      sum += r * r;
    }
  return sum;
}

bool points_in_front_of_camera(const Extrinsics& e, std::span<const PlaneView> views) {
  for (const auto& v : views)
    for (const auto& p : v.laser_points)
      if (!((e.rotation * in_scan_plane(p) + e.translation).z() > 0.0)) return false;
  return true;
}

// Gauss-Newton normal equations of the point-to-plane residuals, for a rotation increment w applied
// on the left (R <- exp([w]x) R) and a translation increment: dr/dw = (R p) x n, dr/dT = n.
void normal_equations(const Extrinsics& e, std::span<const PlaneView> views, Matrix6d& jtj, Vector6d& jtr) {
  jtj.setZero();
  jtr.setZero();
  for (const auto& v : views) {
    const Eigen::Vector3d& n = v.plane.normal;
    for (const auto& p : v.laser_points) {
      const Eigen::Vector3d rotated = e.rotation * in_scan_plane(p);
      const double r = n.dot(rotated + e.translation) - v.plane.distance;
      Vector6d j;
      j << rotated.cross(n), n;
      jtj.noalias() += j * j.transpose();
      jtr.noalias() += j * r;
    }
  }
}

Extrinsics apply_increment(const Extrinsics& e, const Vector6d& step) {
  Extrinsics out = e;
  const Eigen::Vector3d w = step.head<3>();
  const double angle = w.norm();
  if (angle > 0.0) out.rotation = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * e.rotation;
  out.translation += step.tail<3>();
  return out;
}

struct Refined {
  Extrinsics extrinsics;
  double cost = 0.0;  // sum of squared residuals, m^2
  int iterations = 0;
};

// Levenberg-Marquardt with Marquardt's diagonal scaling.
Refined refine(const Extrinsics& start, std::span<const PlaneView> views, int max_iterations) {
  Refined state{start, sum_of_squares(start, views), 0};
  double lambda = 1e-3;
  Matrix6d jtj;
  Vector6d jtr;
  for (int it = 0; it < max_iterations; ++it) {
    normal_equations(state.extrinsics, views, jtj, jtr);
    bool improved = false;
    while (lambda < 1e12) {
      Matrix6d damped = jtj;
      for (int i = 0; i < 6; ++i) damped(i, i) += lambda * (jtj(i, i) + 1e-12);
      const Vector6d step = -damped.ldlt().solve(jtr);
      const Extrinsics candidate = apply_increment(state.extrinsics, step);
      const double cost = sum_of_squares(candidate, views);
      if (cost < state.cost) {
        const double decrease = state.cost - cost;
        state.extrinsics = candidate;
        state.cost = cost;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        state.iterations = it + 1;
        if (step.norm() < 1e-12 || decrease <= 1e-15 * cost) return state;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;  // no step lowers the cost: a minimum
  }
  return state;
}

// The translation that best fits the planes for a fixed rotation: linear in T.
Extrinsics with_best_translation(const Eigen::Matrix3d& rotation, std::span<const PlaneView> views) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& v : views) {
    const Eigen::Vector3d& n = v.plane.normal;
    for (const auto& p : v.laser_points) {
      a += n * n.transpose();
      b += n * (v.plane.distance - n.dot(rotation * in_scan_plane(p)));
    }
  }
  return Extrinsics{rotation, a.ldlt().solve(b)};
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * fix * svd.matrixV().transpose();
}

// The 24 rotations that map each axis onto a (signed) axis: a coarse cover of SO(3) from which the
// refinement reaches the right basin whatever the mounting.
std::vector<Eigen::Matrix3d> axis_aligned_rotations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& perm : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
      for (int row = 0; row < 3; ++row) r(row, perm[row]) = (signs >> row & 1) ? -1.0 : 1.0;
      if (r.determinant() > 0.0) out.push_back(r);
    }
  return out;
}

double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * rad_to_deg;
}

double normal_spread_deg(std::span<const PlaneView> views) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& v : views) scatter += v.plane.normal * v.plane.normal.transpose();
  scatter /= static_cast<double>(views.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  const double smallest = std::max(eigen.eigenvalues()(0), 0.0);
  return std::asin(std::min(std::sqrt(smallest), 1.0)) * rad_to_deg;
}

void check_input(std::span<const PlaneView> views, const ExtrinsicOptions& options) {
  if (views.size() < 3)
    throw CalibrationError(fmt::format(
        "{} view(s): at least 3 views of the board in different orientations are needed (5 or more "
        "recommended)",
        views.size()));
  for (const auto& v : views) {
    if (v.laser_points.size() < options.min_points_per_view)
      throw CalibrationError(fmt::format("{}: {} laser point(s) on the board; at least {} are needed", v.name,
                                         v.laser_points.size(), options.min_points_per_view));
    const double norm = v.plane.normal.norm();
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6 || !std::isfinite(v.plane.distance) ||
        v.plane.distance <= 0.0)
      throw CalibrationError(
          fmt::format("{}: the board plane needs a unit normal and a distance > 0 (got |n| = {}, d = {})",
                      v.name, norm, v.plane.distance));
    for (const auto& p : v.laser_points)
      if (!p.allFinite()) throw CalibrationError(v.name + ": a laser point is not finite");
  }
  const double spread = normal_spread_deg(views);
  if (spread < options.min_normal_spread_deg)
    throw CalibrationError(fmt::format(
        "the board normals of the {} views are (nearly) parallel or coplanar: they leave their common "
        "plane by {:.2f} deg RMS (at least {:.1f} deg needed), so the translation along one direction "
        "is undetermined; capture the board tilted about two different axes",
        views.size(), spread, options.min_normal_spread_deg));
}

}  // namespace

double plane_residual(const Extrinsics& e, const Plane& plane, const Eigen::Vector2d& laser_point) {
  return plane.normal.dot(e.rotation * in_scan_plane(laser_point) + e.translation) - plane.distance;
}

std::optional<Extrinsics> linear_extrinsic_estimate(std::span<const PlaneView> views) {
  if (views.size() < 5) return std::nullopt;
  const auto rows = static_cast<Eigen::Index>(point_count(views));
  Eigen::MatrixXd a(rows, 9);
  Eigen::VectorXd b(rows);
  Eigen::Index row = 0;
  for (const auto& v : views) {
    const Eigen::RowVector3d n = v.plane.normal.transpose();
    for (const auto& p : v.laser_points) {
      // n^T [r1 r2 T] (x, y, 1)^T = d, the unknowns stacked column by column.
      a.row(row) << p.x() * n, p.y() * n, n;
      b(row) = v.plane.distance;
      ++row;
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sigma = svd.singularValues();
  if (!(sigma(8) > 1e-6 * sigma(0))) return std::nullopt;
  const Eigen::VectorXd h = svd.solve(b);
  const Eigen::Vector3d r1 = h.segment<3>(0);
  const Eigen::Vector3d r2 = h.segment<3>(3);
  Eigen::Matrix3d m;
  m << r1, r2, r1.cross(r2);
  if (!m.allFinite()) return std::nullopt;
  return Extrinsics{nearest_rotation(m), h.segment<3>(6)};
}

ExtrinsicCalibration calibrate_extrinsic(std::span<const PlaneView> views, const ExtrinsicOptions& options) {
  check_input(views, options);
  ExtrinsicCalibration result;
  result.normal_spread_deg = normal_spread_deg(views);
  result.linear_estimate = linear_extrinsic_estimate(views);

  struct Start {
    Extrinsics extrinsics;
    const char* label;
  };
  std::vector<Start> starts;
  if (result.linear_estimate) starts.push_back({*result.linear_estimate, "linear"});
  if (options.initial_guess) starts.push_back({*options.initial_guess, "initial guess"});
  for (const auto& r : axis_aligned_rotations())
    starts.push_back({with_best_translation(r, views), "axis-aligned rotation"});

  std::vector<std::pair<Refined, const char*>> solutions;
  for (const auto& start : starts) {
    auto refined = refine(start.extrinsics, views, options.max_iterations);
    if (points_in_front_of_camera(refined.extrinsics, views)) solutions.emplace_back(refined, start.label);
  }
  if (solutions.empty())
    throw CalibrationError(
        "no solution puts the laser's board points in front of the camera: check that each view's laser "
        "points and image belong together");
  // Starts that reach the same minimum differ only by rounding; report the first of them (the
  // linear estimate when there is one).
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& s : solutions) lowest = std::min(lowest, s.first.cost);
  const auto best = std::find_if(solutions.begin(), solutions.end(), [&](const auto& s) {
    return s.first.cost <= lowest * (1.0 + 1e-9) + 1e-18;
  });
  const Refined& solution = best->first;
  result.extrinsics = solution.extrinsics;
  result.start = best->second;
  result.iterations = solution.iterations;
  const Eigen::AngleAxisd axis_angle(solution.extrinsics.rotation);
  result.rotation_vector = axis_angle.axis() * axis_angle.angle();

  const auto n = point_count(views);
  result.rms_mm = 1000.0 * std::sqrt(solution.cost / static_cast<double>(n));
  std::vector<double> view_rms;
  for (const auto& v : views) {
    double sum = 0.0, sum_sq = 0.0;
    for (const auto& p : v.laser_points) {
      const double r = plane_residual(solution.extrinsics, v.plane, p);
      sum += r;
      sum_sq += r * r;
    }
    const auto count = static_cast<double>(v.laser_points.size());
    result.views.push_back(
        {v.name, v.laser_points.size(), 1000.0 * std::sqrt(sum_sq / count), 1000.0 * sum / count});
    view_rms.push_back(result.views.back().rms_mm);
  }

  Matrix6d jtj;
  Vector6d jtr;
  normal_equations(solution.extrinsics, views, jtj, jtr);
  const double dof = std::max(1.0, static_cast<double>(n) - 6.0);
  const Matrix6d covariance = (solution.cost / dof) * jtj.inverse();
  for (int i = 0; i < 3; ++i) {
    result.rotation_sigma_deg(i) = std::sqrt(std::max(covariance(i, i), 0.0)) * rad_to_deg;
    result.translation_sigma_mm(i) = 1000.0 * std::sqrt(std::max(covariance(i + 3, i + 3), 0.0));
  }
  const Vector6d scale = jtj.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Matrix6d normalised = scale.asDiagonal() * jtj * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(normalised);
  result.condition_number = eigen.eigenvalues()(5) / std::max(eigen.eigenvalues()(0), 1e-300);

  if (views.size() < options.recommended_views)
    result.warnings.push_back(fmt::format(
        "{} views: {} or more are recommended; with fewer there is no linear estimate and the problem "
        "can have several exact solutions",
        views.size(), options.recommended_views));
  if (result.normal_spread_deg < options.warn_normal_spread_deg)
    result.warnings.push_back(
        fmt::format("the board normals leave their common plane by only {:.2f} deg RMS (below {:.1f}): the "
                    "translation is poorly determined; tilt the board about more than one axis",
                    result.normal_spread_deg, options.warn_normal_spread_deg));
  for (const auto& [other, label] : solutions) {
    if (other.cost <= 1.5 * solution.cost &&
        rotation_angle_deg(other.extrinsics.rotation, solution.extrinsics.rotation) > 1.0) {
      result.warnings.push_back(fmt::format(
          "another solution, {:.1f} deg away, fits almost as well (RMS {:.1f} mm vs {:.1f} mm): add views",
          rotation_angle_deg(other.extrinsics.rotation, solution.extrinsics.rotation),
          1000.0 * std::sqrt(other.cost / static_cast<double>(n)), result.rms_mm));
      break;
    }
  }
  std::vector<double> sorted = view_rms;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (const auto& v : result.views) {
    if (v.rms_mm > 3.0 * median && v.rms_mm > 10.0)
      result.warnings.push_back(fmt::format(
          "{} fits worse than the others (RMS {:.1f} mm, median {:.1f} mm): check its laser point selection",
          v.name, v.rms_mm, median));
  }
  return result;
}

}  // namespace ugvwatch::calibration
