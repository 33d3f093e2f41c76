#include "ugvwatch/evaluation/cutout_dataset.hpp"

#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace ugvwatch::evaluation {

static_assert(std::endian::native == std::endian::little, "the cutout file is little-endian");

namespace {

constexpr std::size_t kHeadBytes = 1 + 1 + 1 + 1 + 4 + 4 + 4 + 4;

template <class T>
char* put(char* at, T value) {
  std::memcpy(at, &value, sizeof value);
  return at + sizeof value;
}

}  // namespace

CutoutWriter::CutoutWriter(const std::filesystem::path& path, const laser::CutoutParams& cutout,
                           std::size_t point_windows, const std::string& command)
    : path_(path), cutout_(cutout), point_windows_(point_windows), window_(cutout.points) {
  if (const auto problem = cutout.problem(); !problem.empty()) throw std::invalid_argument(problem);
  if (point_windows > 255) throw std::invalid_argument("point windows per cluster must be at most 255");
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path.string() + ": cannot open for writing");
  record_.resize(record_bytes());
  const nlohmann::json header = {{"format", "ugvwatch-cutouts"},   {"version", 1},
                                 {"points", cutout.points},        {"point_windows", point_windows},
                                 {"width_m", cutout.width_m},      {"depth_m", cutout.depth_m},
                                 {"record_bytes", record_bytes()}, {"command", command}};
  out_ << header.dump() << '\n';
}

std::size_t CutoutWriter::record_bytes() const {
  const std::size_t p = cutout_.points;
  return kHeadBytes + 4 * p + 4 + point_windows_ * (4 * p + 8);
}

void CutoutWriter::add(const Scan& scan, const laser::Cluster& cluster, int label, const CutoutRecordOrigin& origin) {
  const std::size_t p = cutout_.points;
  std::fill(record_.begin(), record_.end(), 0);
  char* at = record_.data();
  at = put<std::int8_t>(at, static_cast<std::int8_t>(label > 0 ? 1 : -1));
  at = put<std::uint8_t>(at, static_cast<std::uint8_t>(origin.source));
  at = put<std::uint8_t>(at, origin.block);
  at = put<std::uint8_t>(at, origin.in_arc ? 1 : 0);
  at = put<std::uint32_t>(at, origin.run);
  at = put<std::uint32_t>(at, origin.scan);
  at = put<float>(at, static_cast<float>(cluster.range_m));
  at = put<float>(at, static_cast<float>(cluster.bearing_rad));
  laser::make_cutout(scan, cluster.bearing_rad, cluster.range_m, cutout_, window_);
  std::memcpy(at, window_.data(), 4 * p);
  at += 4 * p;
  const std::size_t n = cluster.points.size();
  const std::size_t count = std::min(point_windows_, n);
  at = put<std::uint8_t>(at, static_cast<std::uint8_t>(count));
  at += 3;
  char* offsets = at + point_windows_ * 4 * p;
  for (std::size_t j = 0; j < count; ++j) {
    // Readings spread evenly over the cluster, so that its edges and its middle are both seen.
    const laser::Point2 q = cluster.points[(2 * j + 1) * n / (2 * count)];
    const double bearing = std::atan2(q.y, q.x);
    laser::make_cutout(scan, bearing, std::hypot(q.x, q.y), cutout_, window_);
    std::memcpy(at + j * 4 * p, window_.data(), 4 * p);
    const double dx = cluster.centroid.x - q.x;
    const double dy = cluster.centroid.y - q.y;
    const double along = dx * std::cos(bearing) + dy * std::sin(bearing);
    const double across = -dx * std::sin(bearing) + dy * std::cos(bearing);
    put<float>(put<float>(offsets + j * 8, static_cast<float>(along)), static_cast<float>(across));
  }
  out_.write(record_.data(), static_cast<std::streamsize>(record_.size()));
  ++records_;
  positives_ += label > 0 ? 1 : 0;
}

void CutoutWriter::close() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed");
  out_.close();
}

}  // namespace ugvwatch::evaluation
