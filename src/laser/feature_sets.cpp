// The three feature sets of Fotiadis et al. 2013 built from the basis, and the mask machinery that
// lets a trained model compute only what it reads.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ugvwatch/laser/features.hpp"

namespace ugvwatch::laser {
namespace {

// Layout of the proposed set (section 4.2): five blocks.
constexpr std::size_t kScaledCount = kBasisFeatureCount - 1;  // features 2..13
constexpr std::size_t kBlockDivDist = kBasisFeatureCount;
constexpr std::size_t kBlockMulDist = 2 * kBasisFeatureCount;
constexpr std::size_t kBlockDivN = 3 * kBasisFeatureCount;
constexpr std::size_t kBlockMulN = kBlockDivN + kScaledCount;
constexpr std::size_t kProposedCount = kBlockMulN + kScaledCount;  // 63
static_assert(kProposedCount == 63);
// proposed_context: the proposed set, then the context features.
constexpr std::size_t kFreeMarginIndex = kProposedCount;
constexpr std::size_t kNearestClusterIndex = kProposedCount + 1;
constexpr std::size_t kProposedContextCount = kProposedCount + 2;  // 65
static_assert(kProposedContextCount <= kMaxFeatureCount);

enum class Derivation { basis, div_dist, mul_dist, div_n, mul_n, dist, free_margin, nearest_cluster };

struct Source {
  Derivation how;
  std::size_t basis = 0;  // basis index the feature is derived from (unused for dist)
};

Source source_of(FeatureSet set, std::size_t index) {
  if (index >= feature_count(set)) {
    throw std::out_of_range("feature index " + std::to_string(index) + " is outside the '" +
                            std::string(to_string(set)) + "' set of " + std::to_string(feature_count(set)));
  }
  if (index < kBasisFeatureCount) return {Derivation::basis, index};
  if (set == FeatureSet::basis_dist) return {Derivation::dist, 0};
  if (index == kFreeMarginIndex) return {Derivation::free_margin, 0};
  if (index == kNearestClusterIndex) return {Derivation::nearest_cluster, 0};
  if (index < kBlockMulDist) return {Derivation::div_dist, index - kBlockDivDist};
  if (index < kBlockDivN) return {Derivation::mul_dist, index - kBlockMulDist};
  if (index < kBlockMulN) return {Derivation::div_n, index - kBlockDivN + 1};
  return {Derivation::mul_n, index - kBlockMulN + 1};
}

}  // namespace

std::size_t feature_count(FeatureSet set) {
  switch (set) {
    case FeatureSet::basis:
      return kBasisFeatureCount;
    case FeatureSet::basis_dist:
      return kBasisFeatureCount + 1;
    case FeatureSet::proposed:
      return kProposedCount;
    case FeatureSet::proposed_context:
      return kProposedContextCount;
  }
  throw std::invalid_argument("unknown feature set " + std::to_string(static_cast<int>(set)));
}

std::string_view to_string(FeatureSet set) {
  switch (set) {
    case FeatureSet::basis:
      return "basis";
    case FeatureSet::basis_dist:
      return "basis_dist";
    case FeatureSet::proposed:
      return "proposed";
    case FeatureSet::proposed_context:
      return "proposed_context";
  }
  return "unknown";
}

bool uses_context(FeatureSet set) {
  return set == FeatureSet::proposed_context;
}

std::optional<FeatureSet> parse_feature_set(std::string_view name) {
  for (FeatureSet s :
       {FeatureSet::basis, FeatureSet::basis_dist, FeatureSet::proposed, FeatureSet::proposed_context}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

std::string feature_name(FeatureSet set, std::size_t index) {
  const Source src = source_of(set, index);
  const std::string base(basis_feature_name(static_cast<BasisFeature>(src.basis)));
  switch (src.how) {
    case Derivation::basis:
      return base;
    case Derivation::div_dist:
      return base + "/dist";
    case Derivation::mul_dist:
      return base + "*dist";
    case Derivation::div_n:
      return base + "/n";
    case Derivation::mul_n:
      return base + "*n";
    case Derivation::dist:
      return "dist";
    case Derivation::free_margin:
      return "free_margin";
    case Derivation::nearest_cluster:
      return "nearest_cluster";
  }
  return base;
}

FeatureMask FeatureMask::all(FeatureSet set) {
  FeatureMask mask;
  for (std::size_t i = 0; i < feature_count(set); ++i) mask.set(i);
  return mask;
}

void FeatureMask::set(std::size_t index) {
  if (index >= kMaxFeatureCount) {
    throw std::out_of_range("feature index " + std::to_string(index) +
                            " >= " + std::to_string(kMaxFeatureCount));
  }
  bits_.set(index);
}

std::vector<std::size_t> FeatureMask::indices() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < kMaxFeatureCount; ++i) {
    if (bits_.test(i)) out.push_back(i);
  }
  return out;
}

FeatureMask& FeatureMask::operator|=(const FeatureMask& other) {
  bits_ |= other.bits_;
  return *this;
}

BasisMask basis_dependencies(FeatureSet set, const FeatureMask& used) {
  BasisMask needed;
  for (std::size_t i = 0; i < kMaxFeatureCount; ++i) {
    if (!used.test(i)) continue;
    const Source src = source_of(set, i);
    if (src.how != Derivation::dist && src.how != Derivation::free_margin &&
        src.how != Derivation::nearest_cluster)
      needed.set(src.basis);
  }
  return needed;
}

void expand_features(const BasisFeatures& basis, double distance_m, const ClusterContext& context,
                     FeatureSet set, const FeatureMask& used, std::span<double> out) {
  const std::size_t count = feature_count(set);
  if (out.size() != count) {
    throw std::invalid_argument("expand_features: output has " + std::to_string(out.size()) +
                                " entries, the '" + std::string(to_string(set)) + "' set needs " +
                                std::to_string(count));
  }
  const double dist = std::max(distance_m, kMinFeatureDistanceM);
  const double n = basis[static_cast<std::size_t>(BasisFeature::num_points)];
  for (std::size_t i = 0; i < count; ++i) {
    if (!used.test(i)) {
      out[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const Source src = source_of(set, i);
    const double b = basis[src.basis];
    switch (src.how) {
      case Derivation::basis:
        out[i] = b;
        break;
      case Derivation::div_dist:
        out[i] = b / dist;
        break;
      case Derivation::mul_dist:
        out[i] = b * dist;
        break;
      case Derivation::div_n:
        out[i] = b / n;
        break;
      case Derivation::mul_n:
        out[i] = b * n;
        break;
      case Derivation::dist:
        out[i] = dist;
        break;
      case Derivation::free_margin:
        out[i] = context.free_margin_m;
        break;
      case Derivation::nearest_cluster:
        out[i] = context.nearest_cluster_m;
        break;
    }
  }
}

namespace {
void require_no_context(FeatureSet set, const char* what) {
  if (uses_context(set)) {
    throw std::invalid_argument(std::string(what) + ": the '" + std::string(to_string(set)) +
                                "' set needs the cluster's context (ClusterContext)");
  }
}
}  // namespace

void expand_features(const BasisFeatures& basis, double distance_m, FeatureSet set, const FeatureMask& used,
                     std::span<double> out) {
  require_no_context(set, "expand_features");
  expand_features(basis, distance_m, ClusterContext{}, set, used, out);
}

std::vector<double> compute_features(const Cluster& cluster, const ClusterContext& context, FeatureSet set) {
  FeatureExtractor extractor(set);
  std::vector<double> out(extractor.size());
  extractor.compute(cluster, context, out);
  return out;
}

std::vector<double> compute_features(const Cluster& cluster, FeatureSet set) {
  require_no_context(set, "compute_features");
  return compute_features(cluster, ClusterContext{}, set);
}

FeatureExtractor::FeatureExtractor(FeatureSet set) : FeatureExtractor(set, FeatureMask::all(set)) {}

FeatureExtractor::FeatureExtractor(FeatureSet set, FeatureMask used)
    : set_(set), used_(used), basis_needed_(basis_dependencies(set, used)) {}

void FeatureExtractor::compute(const Cluster& cluster, const ClusterContext& context, std::span<double> out) {
  const BasisFeatures basis = detail::compute_basis_features(cluster.points, basis_needed_, scratch_);
  expand_features(basis, cluster.range_m, context, set_, used_, out);
}

void FeatureExtractor::compute(const Cluster& cluster, std::span<double> out) {
  require_no_context(set_, "FeatureExtractor::compute");
  compute(cluster, ClusterContext{}, out);
}

}  // namespace ugvwatch::laser
