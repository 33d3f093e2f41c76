// Context features on hand-built scans: expected values are worked out from the definitions in
// docs/laser.md ("Context features").
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ugvwatch/laser/context_features.hpp"
#include "ugvwatch/laser/features.hpp"
#include "ugvwatch/laser/segmentation.hpp"

using namespace ugvwatch;
using namespace ugvwatch::laser;
using Catch::Matchers::Contains;

namespace {

constexpr std::uint32_t kErrorCode = 1;  // a SCIP error code (< 23)

// 0.01 rad per reading from bearing 0, readings 23 mm .. 60 m valid.
Scan scan_of(std::vector<std::uint32_t> ranges_mm) {
  Scan scan;
  scan.geometry.angle_increment_rad = 0.01;
  scan.geometry.min_range_mm = 23;
  scan.geometry.max_range_mm = 60000;
  scan.ranges_mm = std::move(ranges_mm);
  return scan;
}

// The cluster of readings first..last of `scan`, its points where the readings put them.
Cluster cluster_of(const Scan& scan, std::size_t first, std::size_t last) {
  std::vector<std::size_t> indices;
  std::vector<Point2> points;
  for (std::size_t i = first; i <= last; ++i) {
    indices.push_back(i);
    points.push_back(point_from_polar(scan.ranges_mm[i] * 1e-3, scan.geometry.bearing_rad(i)));
  }
  return make_cluster(std::move(indices), std::move(points));
}

constexpr double kTight = 1e-12;

}  // namespace

TEST_CASE("laser: context of a lone cluster: the whole scan, nothing beside it", "[laser][context]") {
  const Scan scan = scan_of({1000, 1000, 1000, 1000, 1000});
  const std::vector<Cluster> clusters{cluster_of(scan, 0, 4)};
  const auto ctx = compute_context_features(scan, clusters);
  REQUIRE(ctx.size() == 1);
  // No reading before index 0 nor after index 4: both sides count as the cap.
  CHECK(ctx[0].free_margin_m == kMaxFreeMarginM);
  // No other cluster: the cap.
  CHECK(ctx[0].nearest_cluster_m == kMaxNearestClusterM);
  CHECK(compute_context_features(scan, std::vector<Cluster>{}).empty());
}

TEST_CASE("laser: context of a cluster between two walls: the nearer side counts", "[laser][context]") {
  // Wall readings at 3.0 m and 2.5 m on either side of an object at 1 m.
  const Scan scan = scan_of({3000, 3000, 1000, 1000, 1000, 2500, 2500});
  const std::vector<Cluster> clusters{cluster_of(scan, 2, 4)};
  const auto ctx = compute_context_features(scan, clusters);
  // before = 3.0 - 1.0 = 2.0, after = 2.5 - 1.0 = 1.5.
  CHECK(ctx[0].free_margin_m == Approx(1.5).margin(kTight));

  SECTION("an object behind what is next to it has a negative margin") {
    const Scan behind = scan_of({1200, 2000, 2000, 2000, 3500});
    const auto c = compute_context_features(behind, std::vector<Cluster>{cluster_of(behind, 1, 3)});
    // before = 1.2 - 2.0 = -0.8, after = 3.5 - 2.0 = 1.5.
    CHECK(c[0].free_margin_m == Approx(-0.8).margin(kTight));
  }
  SECTION("the margin is clamped to [-2, 2] m") {
    const Scan far = scan_of({1000, 4000, 4000, 4000, 9000});
    CHECK(compute_context_features(far, std::vector<Cluster>{cluster_of(far, 1, 3)})[0].free_margin_m ==
          -kMaxFreeMarginM);  // before = 1.0 - 4.0 = -3
    const Scan open = scan_of({9000, 4000, 4000, 4000, 9000});
    CHECK(compute_context_features(open, std::vector<Cluster>{cluster_of(open, 1, 3)})[0].free_margin_m ==
          kMaxFreeMarginM);  // both sides 5 m
  }
}

TEST_CASE("laser: context of a cluster next to invalid readings: they count as 30 m", "[laser][context]") {
  // An error code before an object at 29.2 m, a valid reading at 31 m after it.
  const Scan scan = scan_of({kErrorCode, 29200, 29200, 29200, 31000});
  const auto ctx = compute_context_features(scan, std::vector<Cluster>{cluster_of(scan, 1, 3)});
  // before = 30 - 29.2 = 0.8 (not 0.001 - 29.2), after = 31 - 29.2 = 1.8.
  CHECK(ctx[0].free_margin_m == Approx(0.8).margin(1e-9));

  SECTION("beyond DMAX is invalid too") {
    Scan beyond = scan_of({31000, 29200, 29200, 29200, 60001});
    const auto c = compute_context_features(beyond, std::vector<Cluster>{cluster_of(beyond, 1, 3)});
    // after = 30 - 29.2 = 0.8 (the reading above DMAX is invalid), before = 31 - 29.2 = 1.8.
    CHECK(c[0].free_margin_m == Approx(0.8).margin(1e-9));
  }
  SECTION("a near object beside a hole stands free") {
    const Scan near = scan_of({kErrorCode, 1000, 1000, 1000, kErrorCode});
    CHECK(compute_context_features(near, std::vector<Cluster>{cluster_of(near, 1, 3)})[0].free_margin_m ==
          kMaxFreeMarginM);  // 30 - 1 = 29 on both sides, clamped
  }
}

TEST_CASE("laser: context of two clusters 0.4 m apart: each is the other's nearest", "[laser][context]") {
  // Hand-placed points: centroids (2, 0), (2, 0.4) and (6, 0), 4 m from both others.
  const std::vector<Cluster> clusters{
      make_cluster({1, 2, 3}, {{2.0, -0.05}, {2.0, 0.0}, {2.0, 0.05}}),
      make_cluster({5, 6, 7}, {{2.0, 0.35}, {2.0, 0.4}, {2.0, 0.45}}),
      make_cluster({9, 10, 11}, {{6.0, -0.05}, {6.0, 0.0}, {6.0, 0.05}}),
  };
  const Scan scan = scan_of(std::vector<std::uint32_t>(13, 8000));
  const auto ctx = compute_context_features(scan, clusters);
  REQUIRE(ctx.size() == 3);
  CHECK(ctx[0].nearest_cluster_m == Approx(0.4).margin(kTight));
  CHECK(ctx[1].nearest_cluster_m == Approx(0.4).margin(kTight));
  CHECK(ctx[2].nearest_cluster_m == kMaxNearestClusterM);  // 4 m, capped at 3 m

  SECTION("storage is reused") {
    std::vector<ClusterContext> out;
    out.reserve(8);
    const auto* data = out.data();
    compute_context_features(scan, clusters, out);
    compute_context_features(scan, std::span(clusters).first(1), out);
    CHECK(out.data() == data);
    REQUIRE(out.size() == 1);
    CHECK(out[0].nearest_cluster_m == kMaxNearestClusterM);
  }
}

TEST_CASE("laser: context of the segmenter's clusters", "[laser][context]") {
  // Two 5-reading objects at 2 m, 0.52 m apart, in front of a 4 m background.
  std::vector<std::uint32_t> ranges(60, 4000);
  for (std::size_t i = 10; i < 15; ++i) ranges[i] = 2000;
  for (std::size_t i = 40; i < 45; ++i) ranges[i] = 2000;
  const Scan scan = scan_of(ranges);
  Segmenter segmenter;
  const auto clusters = segmenter.segment(scan);
  const auto ctx = compute_context_features(scan, clusters);
  REQUIRE(ctx.size() == clusters.size());
  std::size_t objects = 0;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    CHECK(ctx[i].nearest_cluster_m > 0.0);
    CHECK(ctx[i].nearest_cluster_m <= kMaxNearestClusterM);
    if (clusters[i].range_m > 3.0) continue;
    ++objects;
    CHECK(ctx[i].free_margin_m == Approx(2.0).margin(1e-9));  // 4 m behind, 2 m in front
  }
  CHECK(objects == 2);
}

TEST_CASE("laser: context features reject clusters that do not fit the scan", "[laser][context]") {
  const Scan scan = scan_of({1000, 1000, 1000});
  Cluster empty;
  CHECK_THROWS_WITH(compute_context_features(scan, std::vector<Cluster>{empty}), Contains("no indices"));
  const Cluster outside = make_cluster({1, 2, 3}, {{1.0, 0.0}, {1.0, 0.01}, {1.0, 0.02}});
  CHECK_THROWS_WITH(compute_context_features(scan, std::vector<Cluster>{outside}),
                    Contains("outside the scan"));
}

TEST_CASE("laser: the proposed_context set is proposed, then the two context features", "[laser][context]") {
  CHECK(feature_count(FeatureSet::proposed_context) == 65);
  CHECK(parse_feature_set("proposed_context") == FeatureSet::proposed_context);
  CHECK(to_string(FeatureSet::proposed_context) == "proposed_context");
  CHECK(uses_context(FeatureSet::proposed_context));
  CHECK_FALSE(uses_context(FeatureSet::proposed));
  CHECK(feature_name(FeatureSet::proposed_context, 16) == "width/dist");
  CHECK(feature_name(FeatureSet::proposed_context, 63) == "free_margin");
  CHECK(feature_name(FeatureSet::proposed_context, 64) == "nearest_cluster");
  CHECK_THROWS_AS(feature_name(FeatureSet::proposed_context, 65), std::out_of_range);

  const Cluster c = make_cluster({0, 1, 2, 3}, {{3.0, 0.0}, {3.02, 0.05}, {3.0, 0.1}, {3.05, 0.16}});
  const ClusterContext context{-0.7, 1.25};
  const auto p = compute_features(c, FeatureSet::proposed);
  const auto pc = compute_features(c, context, FeatureSet::proposed_context);
  REQUIRE(pc.size() == 65);
  for (std::size_t i = 0; i < 63; ++i) CHECK(pc[i] == p[i]);
  CHECK(pc[63] == -0.7);
  CHECK(pc[64] == 1.25);

  // The context columns need no basis feature.
  FeatureMask used;
  used.set(63);
  used.set(64);
  CHECK(basis_dependencies(FeatureSet::proposed_context, used).none());
  FeatureExtractor extractor(FeatureSet::proposed_context, used);
  std::vector<double> out(65);
  extractor.compute(c, context, out);
  CHECK(out[63] == -0.7);
  CHECK(out[64] == 1.25);
  CHECK(std::isnan(out[0]));

  // Without a context the set cannot be computed, rather than computed from made-up values.
  CHECK_THROWS_WITH(compute_features(c, FeatureSet::proposed_context), Contains("context"));
  CHECK_THROWS_WITH(extractor.compute(c, out), Contains("context"));
  CHECK_THROWS_WITH(
      expand_features(BasisFeatures{}, 1.0, FeatureSet::proposed_context, used, std::span<double>(out)),
      Contains("context"));
  // Feature masks reach past the 64 columns of the widest set before it.
  CHECK(FeatureMask::all(FeatureSet::proposed_context).count() == 65);
}
