#include "ugvwatch/evaluation/laser_dataset.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ugvwatch/evaluation/training_scenes.hpp"
#include "ugvwatch/sim/random.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

namespace ugvwatch::evaluation {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

sim::Scene scene_of(const ScenarioRun& run) {
  sim::Scene scene = make_scene(run.scene, run.seed);
  const SensorVariation& v = run.variation;
  scene.attitude.mount_pitch_rad += v.extra_pitch_rad;
  if (v.mount_height_m) scene.sensor.mount_height_m = *v.mount_height_m;
  if (v.scanner) {
    const ScannerModel& s = *v.scanner;
    if (s.steps_per_turn < 4 || s.beam_count == 0 || !std::isfinite(s.first_bearing_rad) ||
        !(s.max_range_m > 0.1)) {
      throw std::invalid_argument(
          "scenario run: scanner needs steps_per_turn >= 4, beam_count > 0, a finite "
          "first bearing and max_range_m > 0.1");
    }
    ScanGeometry& g = scene.sensor.geometry;
    g.angle_increment_rad = 2.0 * std::numbers::pi / s.steps_per_turn;
    g.angle_of_step0_rad = s.first_bearing_rad;
    g.first_step = 0;
    g.cluster = 1;
    g.max_range_mm = static_cast<std::uint32_t>(std::lround(s.max_range_m * 1000.0));
    scene.sensor.beam_count = s.beam_count;
  }
  return scene;
}

// A plate at distance d whose normal points along `normal_rad`: a beam of bearing phi meets it at
// d / cos(phi - normal_rad).
struct SelfHit {
  std::size_t first = 0;
  std::size_t count = 0;
  double distance_m = 0.0;
  double normal_rad = 0.0;
};

std::vector<SelfHit> self_hits_of(const ScenarioRun& run, const ScanGeometry& g, std::size_t beams) {
  std::vector<SelfHit> out;
  if (!run.variation.self_hits) return out;
  sim::Rng rng(run.seed ^ 0x73656c66ULL);
  for (int edge = 0; edge < 2; ++edge) {
    if (!rng.bernoulli(0.7)) continue;
    SelfHit h;
    h.count = static_cast<std::size_t>(rng.uniform_int(2, 20));
    const auto offset = static_cast<std::size_t>(rng.uniform_int(0, 6));
    h.first = edge == 0 ? offset : beams - offset - h.count;
    h.distance_m = rng.uniform(0.1, 0.8);
    h.normal_rad = g.bearing_rad(h.first + h.count / 2) + rng.uniform(-0.5, 0.5);
    out.push_back(h);
  }
  return out;
}

void apply_self_hits(std::span<const SelfHit> hits, sim::SimulatedScan& s, std::uint64_t key) {
  for (const SelfHit& h : hits) {
    for (std::size_t i = h.first; i < h.first + h.count && i < s.scan.ranges_mm.size(); ++i) {
      const double c = std::cos(s.scan.geometry.bearing_rad(i) - h.normal_rad);
      const double noise =
          0.01 * sim::hashed_normal_pair(sim::mix64(key ^ (i * 0x9e3779b97f4a7c15ULL))).first;
      const double r = h.distance_m / std::max(c, 0.2) + noise;
      s.scan.ranges_mm[i] = static_cast<std::uint32_t>(std::lround(std::max(r, 0.05) * 1000.0));
      s.beams[i].kind = sim::ReturnKind::object;
      s.beams[i].object = sim::no_object;
      s.beams[i].person = sim::no_person;
    }
  }
}

}  // namespace

std::string SensorVariation::describe() const {
  std::string out = fmt::format("pitch {:+.1f} deg", extra_pitch_rad * kDegPerRad);
  if (mount_height_m) out += fmt::format(", height {:.2f} m", *mount_height_m);
  if (self_hits) out += ", self hits";
  if (scanner) {
    out += fmt::format(", {:.4f} deg x {} beams, {:.0f} m", 360.0 / scanner->steps_per_turn,
                       scanner->beam_count, scanner->max_range_m);
  }
  return out;
}

std::string ScenarioRun::describe() const {
  return fmt::format("{} seed {} ({} scans, stride {}, {})", scene, seed, scans, stride,
                     variation.describe());
}

void LaserDataset::add(const laser::BasisFeatures& basis, double distance_m,
                       const laser::ClusterContext& context, int label, SampleOrigin origin) {
  if (label != 1 && label != -1)
    throw std::invalid_argument(fmt::format("laser dataset: label {} is not +1 or -1", label));
  basis_.push_back(basis);
  distance_.push_back(distance_m);
  context_.push_back(context);
  labels_.push_back(label);
  origins_.push_back(origin);
}

void LaserDataset::append(const LaserDataset& other, std::uint32_t run_offset) {
  basis_.insert(basis_.end(), other.basis_.begin(), other.basis_.end());
  distance_.insert(distance_.end(), other.distance_.begin(), other.distance_.end());
  context_.insert(context_.end(), other.context_.begin(), other.context_.end());
  labels_.insert(labels_.end(), other.labels_.begin(), other.labels_.end());
  for (SampleOrigin o : other.origins_) origins_.push_back({o.run + run_offset, o.scan});
  scans_ += other.scans_;
}

std::size_t LaserDataset::positives() const {
  std::size_t n = 0;
  for (int l : labels_) n += l > 0 ? 1 : 0;
  return n;
}

laser::FeatureMatrix LaserDataset::features(laser::FeatureSet set) const {
  const auto mask = laser::FeatureMask::all(set);
  laser::FeatureMatrix out(size(), laser::feature_count(set));
  for (std::size_t i = 0; i < size(); ++i)
    laser::expand_features(basis_[i], distance_[i], context_[i], set, mask, out.row(i));
  return out;
}

LaserDataset build_simulated_dataset(std::span<const ScenarioRun> runs,
                                     const laser::SegmentationParams& segmentation,
                                     const ProgressFn& progress, const ClusterObserver& observe) {
  laser::Segmenter segmenter(segmentation);
  std::vector<laser::Cluster> clusters;
  std::vector<laser::ClusterContext> contexts;
  std::vector<double> scratch;
  LaserDataset out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const ScenarioRun& run = runs[r];
    if (run.scans == 0 || run.stride == 0) {
      throw std::invalid_argument(fmt::format("scenario run {}: scans and stride must be > 0", r + 1));
    }
    sim::SceneSimulator simulator(scene_of(run), run.seed);
    const std::int64_t period = simulator.geometry().scan_period_ns;
    const std::vector<SelfHit> self_hits =
        self_hits_of(run, simulator.geometry(), simulator.scene().sensor.beam_count);
    std::size_t humans = 0;
    const std::size_t before = out.size();
    for (std::size_t s = 0; s < run.scans; ++s) {
      const std::int64_t t_ns = static_cast<std::int64_t>(s * run.stride) * period;
      sim::SimulatedScan scan = simulator.scan_at(t_ns);
      apply_self_hits(self_hits, scan, sim::mix64(run.seed ^ static_cast<std::uint64_t>(t_ns)));
      segmenter.segment(scan.scan, clusters);
      laser::compute_context_features(scan.scan, clusters, contexts);
      for (std::size_t i = 0; i < clusters.size(); ++i) {
        const laser::Cluster& c = clusters[i];
        const bool human = sim::label_cluster(scan, c.indices).is_human;
        humans += human ? 1 : 0;
        const SampleOrigin origin{static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(s)};
        out.add(laser::detail::compute_basis_features(c.points, laser::BasisMask{}.set(), scratch), c.range_m,
                contexts[i], human ? 1 : -1, origin);
        if (observe) observe(scan.scan, c, human ? 1 : -1, origin);
      }
    }
    out.add_scans(run.scans);
    if (progress) {
      progress(fmt::format("run {}/{}: {}: {} clusters, {} human", r + 1, runs.size(), run.describe(),
                           out.size() - before, humans));
    }
  }
  return out;
}

}  // namespace ugvwatch::evaluation
