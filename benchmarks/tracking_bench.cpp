// One tracker update with 10 confirmed tracks and 10 detections (ten people walking circles 1 m
// apart around a point 15 m ahead), with and without odometry: prediction, 10 x 10 gating, the
// assignment, ten Kalman updates and the report. Goal: far below the 25 ms scan period.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "ugvwatch/tracking/tracker.hpp"
#include "ugvwatch/wiring/tracking_options.hpp"

namespace {

using namespace ugvwatch::tracking;

constexpr int kPeople = 10;
constexpr std::int64_t kPeriodNs = 25'000'000;

// Every person goes round in 40 s (0.3 to 1.7 m/s), so the scans repeat after 1600 of them and are
// computed beforehand: the loop times the tracker alone.
class WalkingCrowd {
 public:
  static constexpr std::size_t kScansPerLap = 1600;

  WalkingCrowd() : scans_(kScansPerLap) {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> noise(0.0, 0.05);
    for (std::size_t k = 0; k < kScansPerLap; ++k) {
      const double angle = 2.0 * std::numbers::pi * static_cast<double>(k) / kScansPerLap;
      for (int i = 0; i < kPeople; ++i) {
        const double radius = 2.0 + i;
        scans_[k].push_back({15.0 + radius * std::cos(angle + i) + noise(rng),
                             radius * std::sin(angle + i) + noise(rng), 0.9});
      }
    }
  }

  // The detections of scan k, in the laser frame of a robot standing still.
  [[nodiscard]] const std::vector<Detection>& scan(std::int64_t k) const {
    return scans_[static_cast<std::size_t>(k) % kScansPerLap];
  }

 private:
  std::vector<std::vector<Detection>> scans_;
};

void run(benchmark::State& state, const std::optional<Odometry>& motion) {
  const WalkingCrowd crowd;
  Tracker tracker(ugvwatch::wiring::tracker_params(ugvwatch::config::TrackingSettings{}));
  std::int64_t k = 0;
  for (; k < 100; ++k) tracker.update(k * kPeriodNs, crowd.scan(k), motion);  // every track confirmed
  for (auto _ : state) {
    const TrackerOutput& out = tracker.update(k * kPeriodNs, crowd.scan(k), motion);
    benchmark::DoNotOptimize(out.tracks.data());
    ++k;
  }
  state.counters["confirmed_tracks"] = static_cast<double>(tracker.output().tracks.size());
}

void BM_TrackerUpdate10x10(benchmark::State& state) {
  run(state, std::nullopt);
}
BENCHMARK(BM_TrackerUpdate10x10);

// A zero motion still rotates and shifts every track: the cost of the odometry path.
void BM_TrackerUpdate10x10Odometry(benchmark::State& state) {
  run(state, Odometry{0.0, 0.0, 0.0});
}
BENCHMARK(BM_TrackerUpdate10x10Odometry);

}  // namespace
