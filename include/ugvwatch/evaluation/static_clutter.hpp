// Which clusters of a recording made from a standing vehicle are fixed clutter: furniture, walls,
// the vehicle's own body. A cell of the floor plan that holds a reading in most scans of the
// recording is occupied by something that does not move; a cluster whose points lie mostly in
// such cells is static, and one that does not (a person walking through) is left out. Used to mine
// hard negatives from the unlabelled parts of real recordings and from a site's "empty" minute
// (docs/evaluation.md, "Real scans"; README, "Deploying at a new site").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::evaluation {

struct StaticClutterParams {
  double cell_m = 0.10;            // floor-plan cell size
  double min_occupancy = 0.8;      // a cell is fixed when it holds a reading in this share of scans
  double min_static_points = 0.8;  // a cluster is static when this share of its points is in fixed cells
};

class OccupancyMap {
 public:
  explicit OccupancyMap(StaticClutterParams params = {});

  // Counts the cells that the scan's valid readings fall in (each cell once per scan).
  void add(const Scan& scan);
  [[nodiscard]] std::size_t scans() const { return scans_; }
  // Share of the scans in which the cell of `p` held a reading (or a neighbouring cell did, so that
  // range noise across a cell border does not make a wall look like it moves).
  [[nodiscard]] double occupancy(laser::Point2 p) const;
  [[nodiscard]] bool is_static(const laser::Cluster& cluster) const;

 private:
  struct Cell {
    std::uint32_t count = 0;
    std::uint64_t last_scan = ~std::uint64_t{0};
  };
  [[nodiscard]] std::int64_t key(std::int64_t ix, std::int64_t iy) const;

  StaticClutterParams params_;
  std::unordered_map<std::int64_t, Cell> cells_;
  std::uint64_t scans_ = 0;
};

}  // namespace ugvwatch::evaluation
