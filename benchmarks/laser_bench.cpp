// The laser module on a 1081-reading UTM-30LX-EW scan of a room with people, poles and a box:
// segmentation alone, all 63 features of every cluster, and the whole detector (segment, the
// features the model reads, boosted score, Platt probability). Goal: <= 0.5 ms per scan on one core.
// Also the training time of Real AdaBoost on 100k samples x 63 features, and the shipped model on
// the densest scan of the real development recordings.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>
#include <opencv2/core/utility.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/laser/training.hpp"

namespace {

using namespace ugvwatch;
using namespace ugvwatch::laser;

struct Circle {
  double x, y, r;
};
struct Segment {
  double ax, ay, bx, by;
};

struct Arrangement {
  std::vector<Circle> circles;
  std::vector<Segment> walls;
};

ScanGeometry utm_geometry() {
  ScanGeometry g;
  g.angle_increment_rad = 2.0 * std::numbers::pi / 1440.0;
  g.angle_of_step0_rad = -540.0 * g.angle_increment_rad;
  g.min_range_mm = 23;
  g.max_range_mm = 30000;
  return g;
}

Scan cast(const Arrangement& a) {
  Scan scan;
  scan.geometry = utm_geometry();
  scan.ranges_mm.resize(1081);
  for (std::size_t i = 0; i < scan.ranges_mm.size(); ++i) {
    const double phi = scan.geometry.bearing_rad(i);
    const double dx = std::cos(phi), dy = std::sin(phi);
    double best = std::numeric_limits<double>::infinity();
    for (const Circle& c : a.circles) {
      const double dc = dx * c.x + dy * c.y;
      const double disc = dc * dc - (c.x * c.x + c.y * c.y - c.r * c.r);
      if (disc >= 0.0 && dc - std::sqrt(disc) > 0.0) best = std::min(best, dc - std::sqrt(disc));
    }
    for (const Segment& w : a.walls) {
      const double ex = w.bx - w.ax, ey = w.by - w.ay;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double t = (w.ax * ey - w.ay * ex) / den;
      const double u = (w.ax * dy - w.ay * dx) / den;
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    scan.ranges_mm[i] = best * 1000.0 <= 30000.0 ? static_cast<std::uint32_t>(std::lround(best * 1000.0)) : 1;
  }
  return scan;
}

void add_person(Arrangement& a, double x, double y, double gap) {
  const double half = 0.06 + gap / 2.0;
  const double n = std::hypot(x, y);
  a.circles.push_back({x + half * y / n, y - half * x / n, 0.06});
  a.circles.push_back({x - half * y / n, y + half * x / n, 0.06});
}

// A room 20 x 16 m, four people, two poles, a box.
Scan benchmark_scan() {
  Arrangement a;
  a.walls = {{-4, -8, 16, -8}, {16, -8, 16, 8}, {16, 8, -4, 8}, {-4, 8, -4, -8}};
  a.walls.push_back({5.0, -4.0, 6.0, -4.0});
  a.walls.push_back({6.0, -4.0, 6.0, -3.0});
  a.circles.push_back({4.0, 4.0, 0.15});
  a.circles.push_back({9.0, -1.0, 0.3});
  add_person(a, 3.0, 1.0, 0.15);
  add_person(a, 7.0, 2.5, 0.05);
  add_person(a, 11.0, -3.0, 0.2);
  add_person(a, -2.0, -3.0, 0.1);
  return cast(a);
}

// A model trained on clusters of single objects: people against walls, poles and corners.
Model benchmark_model() {
  std::mt19937_64 rng(7);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  Segmenter segmenter;
  FeatureMatrix x(feature_count(FeatureSet::proposed));
  std::vector<int> y;
  const auto add = [&](const Arrangement& a, int label) {
    for (const Cluster& c : segmenter.segment(cast(a))) {
      x.append_row(compute_features(c, FeatureSet::proposed));
      y.push_back(label);
    }
  };
  for (int i = 0; i < 400; ++i) {
    const double r = uniform(1.0, 12.0), b = uniform(-2.0, 2.0);
    const double cx = r * std::cos(b), cy = r * std::sin(b);
    Arrangement person;
    add_person(person, cx, cy, uniform(0.0, 0.25));
    add(person, 1);
    Arrangement other;
    if (i % 2 == 0) {
      const double t = uniform(0.0, 3.14), l = uniform(0.5, 3.0);
      other.walls.push_back(
          {cx - l * std::cos(t), cy - l * std::sin(t), cx + l * std::cos(t), cy + l * std::sin(t)});
    } else {
      other.circles.push_back({cx, cy, uniform(0.1, 0.6)});
    }
    add(other, -1);
  }
  return train_model(x, y);
}

void BM_Segment(benchmark::State& state) {
  const Scan scan = benchmark_scan();
  Segmenter segmenter;
  std::vector<Cluster> clusters;
  for (auto _ : state) {
    segmenter.segment(scan, clusters);
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters.size());
}
BENCHMARK(BM_Segment)->Unit(benchmark::kMicrosecond);

// Rain or dust: every reading a random range, so nearly every point is a segment of its own and
// merging has the most pairs to compare.
void BM_SegmentNoise(benchmark::State& state) {
  Scan scan;
  scan.geometry = utm_geometry();
  std::mt19937_64 rng(5);
  for (int i = 0; i < 1081; ++i) scan.ranges_mm.push_back(static_cast<std::uint32_t>(500 + rng() % 10000));
  Segmenter segmenter;
  std::vector<Cluster> clusters;
  for (auto _ : state) {
    segmenter.segment(scan, clusters);
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters.size());
}
BENCHMARK(BM_SegmentNoise)->Unit(benchmark::kMicrosecond);

void BM_AllFeatures(benchmark::State& state) {
  const Scan scan = benchmark_scan();
  const std::vector<Cluster> clusters = Segmenter{}.segment(scan);
  FeatureExtractor extractor(FeatureSet::proposed);
  std::vector<double> out(extractor.size());
  for (auto _ : state) {
    for (const Cluster& c : clusters) {
      extractor.compute(c, out);
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.counters["clusters"] = static_cast<double>(clusters.size());
}
BENCHMARK(BM_AllFeatures)->Unit(benchmark::kMicrosecond);

void BM_DetectScan(benchmark::State& state) {
  const Scan scan = benchmark_scan();
  LaserDetector detector(benchmark_model());
  std::vector<LaserDetection> detections;
  for (auto _ : state) {
    detector.detect(scan, detections);
    benchmark::DoNotOptimize(detections.data());
  }
  state.counters["clusters"] = static_cast<double>(detections.size());
  state.counters["used_features"] = static_cast<double>(std::get<laser::Model>(detector.classifier()).used_features().count());
}
BENCHMARK(BM_DetectScan)->Unit(benchmark::kMicrosecond);

void BM_Train100kx63(benchmark::State& state) {
  std::mt19937_64 rng(3);
  const auto normal = [&] {
    const double u1 = 1.0 - static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  const std::size_t rows = 100'000, cols = 63;
  FeatureMatrix x(rows, cols);
  std::vector<int> y(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t f = 0; f < cols; ++f) x(i, f) = normal();
    y[i] = x(i, 3) + 0.5 * x(i, 17) * x(i, 40) + 0.3 * normal() > 0.8 ? 1 : -1;
  }
  for (auto _ : state) {
    const BoostedClassifier h = train_real_adaboost(x, y);
    benchmark::DoNotOptimize(h.learners().data());
  }
}
BENCHMARK(BM_Train100kx63)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace



namespace {

// The densest scan (most clusters) of the real development recordings, with the shipped model:
// the laser module's cost where it is highest on real data (docs/benchmarks.md).
struct DensestRealScan {
  std::optional<Scan> scan;
  std::string error;
};

DensestRealScan densest_real_scan() {
  DensestRealScan out;
  const auto dir = evaluation::real_laser_dir(std::filesystem::path(UGVWATCH_SOURCE_DIR) / ".." / "shared" / "data" /
                                              "real-laser");
  if (!dir) {
    out.error = "real recordings not found (UGVWATCH_REAL_LASER_DIR)";
    return out;
  }
  Segmenter segmenter;
  std::size_t most = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*dir)) {
    if (entry.path().filename().string().find(".jsonl") == std::string::npos) continue;
    for (const auto& s : evaluation::read_real_scans(entry.path()).scans) {
      const auto clusters = segmenter.segment(s.scan).size();
      if (clusters > most) {
        most = clusters;
        out.scan = s.scan;
      }
    }
  }
  if (!out.scan) out.error = "no scans in " + dir->string();
  return out;
}

void BM_DetectDensestRealScan(benchmark::State& state) {
  static const DensestRealScan real = densest_real_scan();
  if (!real.scan) {
    state.SkipWithError(real.error.c_str());
    return;
  }
  LaserDetector detector(load_model(std::filesystem::path(UGVWATCH_SOURCE_DIR) / "models" / "laser-model.txt"));
  std::vector<LaserDetection> detections;
  for (auto _ : state) {
    detector.detect(*real.scan, detections);
    benchmark::DoNotOptimize(detections.data());
  }
  state.counters["clusters"] = static_cast<double>(detections.size());
  state.counters["rounds"] = static_cast<double>(std::get<laser::Model>(detector.classifier()).classifier().learners().size());
}
BENCHMARK(BM_DetectDensestRealScan)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// The same scan through the shipped cutout networks (docs/laser.md, "The cutout network"), on the
// calling thread alone: OpenCV's pool off, as ugvwatchd runs it.
void BM_DetectDensestRealScanCnn(benchmark::State& state) {
  static const DensestRealScan real = densest_real_scan();
  if (!real.scan) {
    state.SkipWithError(real.error.c_str());
    return;
  }
  const char* file = state.range(0) == 0 ? "laser-cnn-cluster.cnn" : "laser-cnn-point.cnn";
  const int threads = cv::getNumThreads();
  cv::setNumThreads(0);
  LaserDetector detector(load_classifier(std::filesystem::path(UGVWATCH_SOURCE_DIR) / "models" / file));
  std::vector<LaserDetection> detections;
  for (auto _ : state) {
    detector.detect(*real.scan, detections);
    benchmark::DoNotOptimize(detections.data());
  }
  cv::setNumThreads(threads);
  std::size_t readings = 0;
  for (const auto& d : detections) readings += d.cluster.indices.size();
  state.counters["clusters"] = static_cast<double>(detections.size());
  state.counters["windows"] = static_cast<double>(state.range(0) == 0 ? detections.size() : readings);
  state.SetLabel(file);
}
BENCHMARK(BM_DetectDensestRealScanCnn)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
