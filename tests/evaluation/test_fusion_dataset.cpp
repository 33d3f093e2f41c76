// A tiny fusion run (20 scan-frame pairs of the moving gym): its samples against the detectors run
// directly, its table rows against fusion::fuse, and its determinism over thread counts.
#include <catch2/catch.hpp>
#include <filesystem>

#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/fusion_dataset.hpp"
#include "ugvwatch/evaluation/fusion_evaluation.hpp"
#include "ugvwatch/evaluation/fusion_report.hpp"
#include "ugvwatch/evaluation/metrics.hpp"
#include "ugvwatch/evaluation/report.hpp"
#include "ugvwatch/fusion/fusion.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/sim/random.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/wiring/laser_options.hpp"
#include "ugvwatch/wiring/vision_options.hpp"

using ugvwatch::testing::TempDir;

namespace ev = ugvwatch::evaluation;
using namespace ugvwatch;

namespace {

std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites() {
  static const auto library =
      sim::load_sample_sprites(std::filesystem::path(UGVWATCH_TEST_CACHE) / "sprites");
  return library;
}

ev::FusionSetup setup(std::size_t threads) {
  ev::FusionSetup s;
  s.laser_model =
      laser::load_model(std::filesystem::path(UGVWATCH_SOURCE_DIR) / "models" / "laser-model-sim.txt");
  const config::Config defaults;
  s.segmentation = wiring::segmentation_params(defaults.segmentation);
  s.calibration = defaults.calibration;
  s.frame_size = {defaults.camera.width, defaults.camera.height};
  s.vision = wiring::vision_options(defaults.vision);
  s.sprites = sprites();
  s.threads = threads;
  return s;
}

ev::FusionRun tiny_run() {
  ev::FusionRun run;
  run.scene = "gym_moving";
  run.seed = 101;
  run.scans = 20;
  run.stride = 5;
  return run;
}

// The data set is computed once for the test cases below (it renders and classifies 20 frames).
const ev::FusionDataset& tiny_dataset() {
  static const ev::FusionDataset data = ev::build_fusion_dataset(tiny_run(), setup(2));
  return data;
}

bool same(const ev::CameraOpinion& a, const ev::CameraOpinion& b) {
  return a.visibility == b.visibility && a.p_camera == b.p_camera && a.svm_score == b.svm_score;
}

}  // namespace

TEST_CASE("fusion data set: the laser and camera opinions are those of the detectors run directly",
          "[evaluation][fusion][dataset]") {
  const ev::FusionDataset& data = tiny_dataset();
  const ev::FusionSetup s = setup(1);
  const ev::FusionRun run = tiny_run();
  REQUIRE(data.scans == run.scans);

  sim::SceneSimulator simulator(sim::ScenarioKind::gym_moving, run.seed);
  laser::LaserDetector detector(*s.laser_model, s.segmentation);
  const vision::CameraModel camera(s.calibration, s.frame_size);
  vision::VisionOptions fixed_options = s.vision;
  fixed_options.method = config::RoiMethod::fixed;
  fixed_options.limits.max_range_m = ev::fixed_method_range_m(s);
  vision::VisionOptions adaptive_options = s.vision;
  adaptive_options.method = config::RoiMethod::adaptive;
  const vision::VisionDetector fixed(camera, s.svm, fixed_options);
  const vision::VisionDetector adaptive(camera, s.svm, adaptive_options);
  const sim::SceneFrameRenderer renderer(s.calibration, s.frame_size.width, s.frame_size.height, s.sprites);
  vision::RoiWorkspace workspace;
  cv::Mat frame;

  std::size_t k = 0, seen_adaptive = 0, seen_fixed = 0, humans_seen = 0, unseen = 0;
  for (std::size_t i = 0; i < run.scans; ++i) {
    const auto t_ns = static_cast<std::int64_t>(i * run.stride) * simulator.geometry().scan_period_ns;
    const sim::SimulatedScan truth = simulator.scan_at(t_ns);
    // Background 0: the renderer's own; the noise seed as documented by the data set.
    renderer.render(truth, sim::hash_combine(run.seed, static_cast<std::uint64_t>(t_ns)), frame);
    for (const laser::LaserDetection& d : detector.detect(truth.scan)) {
      REQUIRE(k < data.samples.size());
      const ev::FusionSample& got = data.samples[k++];
      CHECK(got.scan == i);
      CHECK(got.label == (sim::label_cluster(truth, d.cluster.indices).is_human ? 1 : -1));
      CHECK(got.p_laser == d.probability);
      CHECK(got.laser_score == d.score);
      const vision::ClusterVision a = adaptive.classify(frame, d.cluster, workspace);
      const vision::ClusterVision f = fixed.classify(frame, d.cluster, workspace);
      CHECK(got.adaptive.visibility == a.visibility);
      CHECK(got.adaptive.p_camera == a.p_camera);
      CHECK(got.fixed.visibility == f.visibility);
      CHECK(got.fixed.p_camera == f.p_camera);
      CHECK(got.adaptive.seen() == (a.visibility == vision::Visibility::seen));
      if (got.adaptive.seen()) {
        CHECK(s.svm.platt.probability(got.adaptive.svm_score) ==
              Approx(*got.adaptive.p_camera).margin(1e-12));
      }
      if (got.fixed.seen()) CHECK(d.cluster.range_m <= 2.4 * s.calibration.fy / 128);
      seen_adaptive += got.adaptive.seen() ? 1 : 0;
      seen_fixed += got.fixed.seen() ? 1 : 0;
      humans_seen += got.adaptive.seen() && got.label > 0 ? 1 : 0;
      unseen += got.adaptive.seen() ? 0 : 1;
    }
  }
  CHECK(k == data.samples.size());
  // The run must exercise both kinds of cluster and people in view, or the checks above prove little.
  INFO(seen_adaptive << " seen (adaptive), " << seen_fixed << " (fixed), " << humans_seen << " humans seen, "
                     << unseen << " unseen");
  CHECK(seen_adaptive > 10);
  CHECK(seen_fixed > 10);
  CHECK(humans_seen > 5);
  CHECK(unseen > 10);
}

TEST_CASE("fusion data set: the table rows follow from P_laser, P_camera and fusion::fuse",
          "[evaluation][fusion][dataset]") {
  const ev::FusionDataset& data = tiny_dataset();
  for (const config::RoiMethod method : ev::kRoiMethods) {
    const ev::FusionEvaluation e = ev::evaluate_fusion(data.samples, method, 0.5);
    std::vector<double> p_laser, p_camera, p_max, p_mean, p_bayes, all_laser;
    std::vector<int> labels, all_labels;
    for (const ev::FusionSample& s : data.samples) {
      all_laser.push_back(s.p_laser);
      all_labels.push_back(s.label);
      const auto c = s.opinion(method).p_camera;
      if (!c) continue;
      labels.push_back(s.label);
      p_laser.push_back(s.p_laser);
      p_camera.push_back(*c);
      p_max.push_back(fusion::fuse(config::FusionRule::max, s.p_laser, c));
      p_mean.push_back(fusion::fuse(config::FusionRule::mean, s.p_laser, c));
      p_bayes.push_back(fusion::fuse(config::FusionRule::bayes, s.p_laser, c));
    }
    REQUIRE(e.seen == labels.size());
    CHECK(e.seen_labels == labels);
    using D = ev::FusionDetector;
    CHECK(e.counts(D::laser) == ev::confusion_at(p_laser, labels, 0.5));
    CHECK(e.counts(D::camera) == ev::confusion_at(p_camera, labels, 0.5));
    CHECK(e.counts(D::maximum) == ev::confusion_at(p_max, labels, 0.5));
    CHECK(e.counts(D::mean) == ev::confusion_at(p_mean, labels, 0.5));
    CHECK(e.counts(D::bayes) == ev::confusion_at(p_bayes, labels, 0.5));
    CHECK(e.seen_probabilities[static_cast<std::size_t>(D::bayes)] == p_bayes);
    // The whole-scan laser row is the laser detector over every cluster.
    CHECK(e.all_counts[static_cast<std::size_t>(D::laser)] == ev::confusion_at(all_laser, all_labels, 0.5));
    // At threshold 0.5 mean and Bayes agree: both are >= 0.5 exactly when P_laser + P_camera >= 1.
    CHECK(e.counts(D::mean) == e.counts(D::bayes));

    // The laser row of the table shows those counts.
    const ev::Table t = ev::fusion_table("t", "t", e, sim::ScenarioKind::gym_moving);
    const ev::ConfusionCounts c = e.counts(D::laser);
    CHECK(t.rows[0][9] == std::to_string(c.true_positives));
    CHECK(t.rows[0][10] == std::to_string(c.false_positives));
    CHECK(t.rows[0][11] == std::to_string(c.true_negatives));
    CHECK(t.rows[0][12] == std::to_string(c.false_negatives));
    CHECK(t.rows[0][1] == ev::percent(c.precision()));
  }
}

TEST_CASE("fusion data set: the same seed gives the same data set and tables with any thread count",
          "[evaluation][fusion][dataset]") {
  const ev::FusionDataset& two_threads = tiny_dataset();
  const ev::FusionDataset one_thread = ev::build_fusion_dataset(tiny_run(), setup(1));
  REQUIRE(one_thread.samples.size() == two_threads.samples.size());
  for (std::size_t i = 0; i < one_thread.samples.size(); ++i) {
    const auto& a = one_thread.samples[i];
    const auto& b = two_threads.samples[i];
    INFO("sample " << i);
    CHECK(a.label == b.label);
    CHECK(a.p_laser == b.p_laser);
    CHECK(a.scan == b.scan);
    CHECK(same(a.fixed, b.fixed));
    CHECK(same(a.adaptive, b.adaptive));
  }
  for (const config::RoiMethod method : ev::kRoiMethods) {
    const auto table = [&](const ev::FusionDataset& d) {
      return ev::to_csv(ev::fusion_table("t", "t", ev::evaluate_fusion(d.samples, method), std::nullopt));
    };
    CHECK(table(one_thread) == table(two_threads));
  }
  // Another seed is another scene.
  ev::FusionRun other = tiny_run();
  other.seed = 102;
  other.scans = 4;
  const ev::FusionDataset different = ev::build_fusion_dataset(other, setup(2));
  std::vector<double> first_scans, other_seed;
  for (const auto& x : two_threads.samples) {
    if (x.scan < other.scans) first_scans.push_back(x.p_laser);
  }
  for (const auto& x : different.samples) other_seed.push_back(x.p_laser);
  REQUIRE_FALSE(other_seed.empty());
  CHECK(other_seed != first_scans);
}

TEST_CASE("fusion data set: bad runs are refused with the reason", "[evaluation][fusion]") {
  ev::FusionRun run = tiny_run();
  run.scans = 0;
  CHECK_THROWS_WITH(ev::build_fusion_dataset(run, setup(1)), Catch::Contains("scans and stride"));
  run = tiny_run();
  run.scene = "moon";
  CHECK_THROWS_WITH(ev::build_fusion_dataset(run, setup(1)), Catch::Contains("unknown scene 'moon'"));
  ev::FusionSetup no_model = setup(1);
  no_model.laser_model.reset();
  CHECK_THROWS_WITH(ev::build_fusion_dataset(tiny_run(), no_model), Catch::Contains("no laser model"));
}

TEST_CASE("fusion data set: the fixed method's range is the paper's unless asked otherwise",
          "[evaluation][fusion]") {
  ev::FusionSetup s = setup(1);
  // Eq. 1: a 2.4 m window spans 128 px at 2.4 * fy / 128 m.
  CHECK(ev::fixed_method_range_m(s) == Approx(2.4 * 664.6 / 128));
  s.paper_fixed_range = false;
  CHECK(ev::fixed_method_range_m(s) == s.vision.limits.max_range_m);
}

TEST_CASE("fusion report: sections, tables and PNG files of a tiny run", "[evaluation][fusion][dataset]") {
  const TempDir dir;
  ev::FusionEvaluationPlan plan;
  ev::FusionRun run = tiny_run();
  run.scans = 30;
  plan.runs = {run};
  plan.setup = setup(2);
  ev::Report report;
  ev::add_fusion_evaluation(report, dir.path(), plan);
  const std::string md = report.markdown();
  CHECK_THAT(md, Catch::Contains("Tables 7 and 8"));
  CHECK_THAT(md, Catch::Contains("Table 7(a)"));
  CHECK_THAT(md, Catch::Contains("Table 7(b)"));
  std::vector<std::string> names;
  for (const auto& t : report.tables()) names.push_back(t.name);
  CHECK(names.front() == "fusion_data_gym_moving");
  CHECK(names.back() == "calibration_fusion");
  for (const char* png : {"reliability_fusion_laser.png", "reliability_fusion_camera_fixed.png",
                          "reliability_fusion_camera_adaptive.png"}) {
    INFO(png);
    CHECK(std::filesystem::file_size(dir.path() / png) > 1000);
  }
  // A DET plot per method whose seen clusters hold both classes, else a sentence saying why not.
  const ev::FusionDataset data = ev::build_fusion_dataset(run, plan.setup);
  bool any_det = false;
  for (const config::RoiMethod method : ev::kRoiMethods) {
    const ev::FusionEvaluation e = ev::evaluate_fusion(data.samples, method);
    const bool both = e.seen_humans > 0 && e.seen_humans < e.seen;
    const std::string name = method == config::RoiMethod::fixed ? "fixed" : "adaptive";
    INFO(name << ": " << e.seen << " seen, " << e.seen_humans << " human");
    CHECK(std::filesystem::exists(dir.path() / ("det_fusion_gym_moving_" + name + ".png")) == both);
    CHECK((md.find("No DET curve for the " + std::string(ev::method_name(method))) != std::string::npos) ==
          !both);
    any_det = any_det || both;
  }
  CHECK((std::find(names.begin(), names.end(), "det_fusion_gym_moving") != names.end()) == any_det);
}
