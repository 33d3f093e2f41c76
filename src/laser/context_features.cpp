#include "ugvwatch/laser/context_features.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ugvwatch::laser {
namespace {

double reading_range_m(const Scan& scan, std::size_t index) {
  return scan.valid_reading(index) ? static_cast<double>(scan.ranges_mm[index]) * 1e-3
                                   : kInvalidReadingRangeM;
}

double free_margin(const Scan& scan, const Cluster& c) {
  const std::size_t front = c.indices.front();
  const std::size_t back = c.indices.back();
  const double before =
      front > 0 ? reading_range_m(scan, front - 1) - std::hypot(c.first.x, c.first.y) : kMaxFreeMarginM;
  const double after = back + 1 < scan.ranges_mm.size()
                           ? reading_range_m(scan, back + 1) - std::hypot(c.last.x, c.last.y)
                           : kMaxFreeMarginM;
  return std::clamp(std::min(before, after), -kMaxFreeMarginM, kMaxFreeMarginM);
}

}  // namespace

void compute_context_features(const Scan& scan, std::span<const Cluster> clusters,
                              std::vector<ClusterContext>& out) {
  out.resize(clusters.size());
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const Cluster& c = clusters[i];
    if (c.indices.empty() || c.indices.back() >= scan.ranges_mm.size()) {
      throw std::invalid_argument(
          "context features: cluster " + std::to_string(i) +
          (c.indices.empty()
               ? " has no indices"
               : " has an index outside the scan of " + std::to_string(scan.ranges_mm.size()) + " readings"));
    }
    out[i].free_margin_m = free_margin(scan, c);
    out[i].nearest_cluster_m = kMaxNearestClusterM;
  }
  // Pairs once each: the distance is symmetric.
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    for (std::size_t j = i + 1; j < clusters.size(); ++j) {
      const double d = distance(clusters[i].centroid, clusters[j].centroid);
      out[i].nearest_cluster_m = std::min(out[i].nearest_cluster_m, d);
      out[j].nearest_cluster_m = std::min(out[j].nearest_cluster_m, d);
    }
  }
}

std::vector<ClusterContext> compute_context_features(const Scan& scan, std::span<const Cluster> clusters) {
  std::vector<ClusterContext> out;
  compute_context_features(scan, clusters, out);
  return out;
}

}  // namespace ugvwatch::laser
