// Hard negatives from a new site: a recording of the site with nobody in view (`ugvwatch record`,
// a minute from the standing vehicle). Every cluster whose place stays occupied through the
// recording is fixed clutter of that site and becomes a negative; a cluster that moves (someone
// who walked through the "empty" minute) is left out and counted, so that the user sees it
// (README, "Deploying at a new site").
#pragma once

#include <cstddef>
#include <span>

#include "ugvwatch/evaluation/laser_dataset.hpp"
#include "ugvwatch/evaluation/static_clutter.hpp"
#include "ugvwatch/laser/segmentation.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::evaluation {

struct SiteNegatives {
  LaserDataset negatives;  // the fixed clutter's clusters, label -1, origins' run = `run`
  std::size_t scans = 0;
  std::size_t clusters = 0;  // all clusters of the recording
  std::size_t left_out = 0;  // clusters that moved (or were too rare to be fixed): not used
};

[[nodiscard]] SiteNegatives mine_site_negatives(std::span<const Scan> scans,
                                                const laser::SegmentationParams& segmentation,
                                                const StaticClutterParams& params = {},
                                                std::uint32_t run = 0);

}  // namespace ugvwatch::evaluation
