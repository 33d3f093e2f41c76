// Cluster features: the 13-feature basis of Table 1 of Fotiadis et al. 2013 (definitions after
// Arras, Mozos, Burgard 2007) and the three feature sets built from it. docs/laser.md states each
// definition and the convention for degenerate clusters; every value is finite.
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/laser/context_features.hpp"
#include "ugvwatch/laser/points.hpp"

namespace ugvwatch::laser {

inline constexpr std::size_t kBasisFeatureCount = 13;

// In the order of Table 1 (feature k of the paper is index k-1).
enum class BasisFeature : std::uint8_t {
  num_points,
  std_dev_from_centroid,
  mean_deviation_from_median,
  width,
  linearity,
  circularity,
  radius,
  boundary_length,
  boundary_regularity,
  mean_curvature,
  mean_angular_difference,
  kurtosis,
  aspect_ratio,
};

using BasisFeatures = std::array<double, kBasisFeatureCount>;
using BasisMask = std::bitset<kBasisFeatureCount>;

[[nodiscard]] std::string_view basis_feature_name(BasisFeature feature);

// Radius reported for collinear points (a circle of infinite radius); also the cap for fits.
inline constexpr double kMaxCircleRadiusM = 1000.0;

// Computes the features in `wanted` (the others are 0). Points in boundary order.
[[nodiscard]] BasisFeatures compute_basis_features(std::span<const Point2> points,
                                                   BasisMask wanted = BasisMask{}.set());

enum class FeatureSet : std::uint8_t {
  basis,             // 13: Table 1
  basis_dist,        // 14: Table 1 + distance of the centroid from the sensor
  proposed,          // 63: the paper's section 4.2 set
  proposed_context,  // 65: proposed + the two context features (context_features.hpp)
};

// Whether the set has columns computed from the cluster's context in its scan (ClusterContext).
[[nodiscard]] bool uses_context(FeatureSet set);

[[nodiscard]] std::size_t feature_count(FeatureSet set);
[[nodiscard]] std::string_view to_string(FeatureSet set);
[[nodiscard]] std::optional<FeatureSet> parse_feature_set(std::string_view name);
// A readable name such as "width", "width/dist", "width*n"; throws std::out_of_range.
[[nodiscard]] std::string feature_name(FeatureSet set, std::size_t index);

inline constexpr std::size_t kMaxFeatureCount = 128;

// A set of feature indices of one feature set.
class FeatureMask {
 public:
  FeatureMask() = default;
  [[nodiscard]] static FeatureMask all(FeatureSet set);

  void set(std::size_t index);  // throws std::out_of_range beyond kMaxFeatureCount
  [[nodiscard]] bool test(std::size_t index) const { return index < kMaxFeatureCount && bits_.test(index); }
  [[nodiscard]] std::size_t count() const { return bits_.count(); }
  [[nodiscard]] bool empty() const { return bits_.none(); }
  [[nodiscard]] std::vector<std::size_t> indices() const;
  FeatureMask& operator|=(const FeatureMask& other);

  friend bool operator==(const FeatureMask&, const FeatureMask&) = default;

 private:
  std::bitset<kMaxFeatureCount> bits_;
};

// The basis features the features in `used` are computed from.
[[nodiscard]] BasisMask basis_dependencies(FeatureSet set, const FeatureMask& used);

// Distances below this count as this, so that "feature / distance" stays finite.
inline constexpr double kMinFeatureDistanceM = 1e-3;

// Builds the feature vector of `set` from basis values, the centroid distance and the cluster's
// context. Entries not in `used` are NaN, so that reading one by mistake cannot pass unnoticed.
// out.size() must be feature_count(set).
void expand_features(const BasisFeatures& basis, double distance_m, const ClusterContext& context,
                     FeatureSet set, const FeatureMask& used, std::span<double> out);
// Same for a set without context columns; throws std::invalid_argument for one with them.
void expand_features(const BasisFeatures& basis, double distance_m, FeatureSet set, const FeatureMask& used,
                     std::span<double> out);

// All features of `set` for one cluster (the second throws for a set with context columns).
[[nodiscard]] std::vector<double> compute_features(const Cluster& cluster, const ClusterContext& context,
                                                   FeatureSet set);
[[nodiscard]] std::vector<double> compute_features(const Cluster& cluster, FeatureSet set);

// Computes only what a trained model reads: the basis features its used features depend on.
// Reuses its buffers, so it allocates nothing per cluster.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(FeatureSet set);
  FeatureExtractor(FeatureSet set, FeatureMask used);

  [[nodiscard]] FeatureSet feature_set() const { return set_; }
  [[nodiscard]] std::size_t size() const { return feature_count(set_); }
  // out.size() must be size(); entries outside the mask are NaN. The second throws
  // std::invalid_argument for a set with context columns.
  void compute(const Cluster& cluster, const ClusterContext& context, std::span<double> out);
  void compute(const Cluster& cluster, std::span<double> out);

 private:
  FeatureSet set_;
  FeatureMask used_;
  BasisMask basis_needed_;
  std::vector<double> scratch_;
};

namespace detail {
// compute_basis_features with caller-owned scratch space for the median.
BasisFeatures compute_basis_features(std::span<const Point2> points, BasisMask wanted,
                                     std::vector<double>& scratch);
}  // namespace detail

}  // namespace ugvwatch::laser
