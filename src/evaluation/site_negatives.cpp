#include "ugvwatch/evaluation/site_negatives.hpp"

#include <vector>

#include "ugvwatch/laser/context_features.hpp"
#include "ugvwatch/laser/features.hpp"

namespace ugvwatch::evaluation {

SiteNegatives mine_site_negatives(std::span<const Scan> scans, const laser::SegmentationParams& segmentation,
                                  const StaticClutterParams& params, std::uint32_t run) {
  OccupancyMap map(params);
  for (const Scan& scan : scans) map.add(scan);
  SiteNegatives out;
  laser::Segmenter segmenter(segmentation);
  std::vector<laser::Cluster> clusters;
  std::vector<laser::ClusterContext> contexts;
  std::vector<double> scratch;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    segmenter.segment(scans[s], clusters);
    // Every cluster of the scan, static or not, is context for the others.
    laser::compute_context_features(scans[s], clusters, contexts);
    ++out.scans;
    out.negatives.add_scans(1);
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      const laser::Cluster& c = clusters[i];
      ++out.clusters;
      if (!map.is_static(c)) {
        ++out.left_out;
        continue;
      }
      out.negatives.add(laser::detail::compute_basis_features(c.points, laser::BasisMask{}.set(), scratch),
                        c.range_m, contexts[i], -1, {run, static_cast<std::uint32_t>(s)});
    }
  }
  return out;
}

}  // namespace ugvwatch::evaluation
