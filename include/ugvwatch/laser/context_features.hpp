// Context features of a cluster: what lies next to it in the same scan, which the paper's
// per-cluster shape features do not see. docs/laser.md ("Context features") states the definitions
// and the degenerate cases; every value is finite.
#pragma once

#include <span>
#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::laser {

// The free-standing margin is clamped to [-kMaxFreeMarginM, kMaxFreeMarginM]; a side without a
// reading counts as kMaxFreeMarginM.
inline constexpr double kMaxFreeMarginM = 2.0;
// An invalid reading (Scan::valid_reading false) next to a cluster counts as this range.
inline constexpr double kInvalidReadingRangeM = 30.0;
// The distance to the nearest other cluster is capped at this (also the value of a lone cluster).
inline constexpr double kMaxNearestClusterM = 3.0;

struct ClusterContext {
  // min(before, after): before = range of the reading just before the cluster's first index minus
  // |first|, after = range of the reading just after its last index minus |last|. Positive: the
  // object stands in front of what is next to it.
  double free_margin_m = kMaxFreeMarginM;
  // Distance between this cluster's centroid and the nearest centroid of another cluster.
  double nearest_cluster_m = kMaxNearestClusterM;

  friend bool operator==(const ClusterContext&, const ClusterContext&) = default;
};

// The context of every cluster of `scan` (clusters as the Segmenter made them from that scan:
// indices ascending into scan.ranges_mm), out[i] for clusters[i]. Reuses the storage of `out`: no
// allocation once its capacity holds clusters.size(). Throws std::invalid_argument for a cluster
// without indices or with an index outside the scan.
void compute_context_features(const Scan& scan, std::span<const Cluster> clusters,
                              std::vector<ClusterContext>& out);
[[nodiscard]] std::vector<ClusterContext> compute_context_features(const Scan& scan,
                                                                   std::span<const Cluster> clusters);

}  // namespace ugvwatch::laser
