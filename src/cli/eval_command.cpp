// ugvwatch eval: the paper-style evaluation. Laser: Table 2 per simulated scenario with DET curves,
// and a model trained on the simulator tested on real recordings. Fusion: Tables 7 and 8 per
// simulated scenario (laser, camera, maximum, mean, Bayes; fixed and adaptive projection) on
// rendered camera frames, their DET curves and the calibration of both sensors. Writes Markdown,
// CSV and PNG files into one directory.
#include <filesystem>
#include <iostream>

#include "config_options.hpp"
#include "subcommands.hpp"
#include "ugvwatch/evaluation/fusion_report.hpp"
#include "ugvwatch/evaluation/held_out_comparison.hpp"
#include "ugvwatch/evaluation/laser_report.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/evaluation/training_scenes.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/tracking/tracker_params.hpp"
#include "ugvwatch/tracking/tracking_evaluation.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "ugvwatch/wiring/laser_options.hpp"
#include "ugvwatch/wiring/tracking_options.hpp"
#include "ugvwatch/wiring/vision_options.hpp"

namespace ugvwatch::cli {

namespace {

namespace ev = ugvwatch::evaluation;

struct Options {
  ConfigOptions config;
  std::string out;
  std::string model = "models/laser-model.txt";
  std::string real_dir;
  std::vector<std::string> scenarios{"gym_static", "gym_moving", "outdoor_moving"};
  // Table 3 of the paper: 10,350, 10,800 and 4,000 scans at 40 Hz.
  std::vector<std::size_t> scans{10350, 10800, 4000};
  std::size_t stride = 1;
  std::uint64_t seed = 101;
  std::size_t rounds = 20;
  std::size_t folds = 2;
  std::uint64_t cv_seed = 1;
  bool skip_table2 = false;
  bool skip_real = false;
  // Fusion: the paper's pairs of scans and frames at 8 Hz, i.e. Table 3's scans / 5 at stride 5.
  std::vector<std::string> fusion_scenarios{"gym_static", "gym_moving", "outdoor_moving"};
  std::vector<std::size_t> fusion_scans{2070, 2160, 800};
  std::size_t fusion_stride = 5;
  std::size_t fusion_threads = 0;
  std::string vision_model;  // empty: the configuration's vision.model
  std::string sprite_cache = (std::filesystem::temp_directory_path() / "ugvwatch-sprites").string();
  bool skip_fusion = false;
  bool skip_tracking = false;
  // Classifiers side by side on held-out real blocks: NAME=DIR, DIR holding block-K.* and all.*.
  std::vector<std::string> held_out;
  std::size_t held_out_blocks = 4;
  std::vector<std::string> held_out_scenarios{"gym_static", "gym_moving", "outdoor_moving"};
  std::size_t held_out_sim_scans = 300;
  std::size_t held_out_sim_stride = 10;
};

// Frame backgrounds (index into the synthesizer's defaults): a street for the outdoor scene, a
// building for the others.
std::size_t background_of(const std::string& scene) {
  return scene == "outdoor_moving" ? 1 : 0;
}

// Fills the fusion plan; on failure prints the error and returns the exit code (2: bad arguments, 1:
// missing sample data), else 0.
int fusion_plan(const Options& o, const config::Config& config, const laser::Model& model,
                ev::FusionEvaluationPlan& plan) {
  if (o.fusion_scans.size() != 1 && o.fusion_scans.size() != o.fusion_scenarios.size()) {
    std::cerr << "ugvwatch eval: --fusion-scans: give one count or one per fusion scenario ("
              << o.fusion_scenarios.size() << ")\n";
    return 2;
  }
  for (std::size_t i = 0; i < o.fusion_scenarios.size(); ++i) {
    const std::string& name = o.fusion_scenarios[i];
    if (!ev::is_scene_name(name)) {
      std::cerr << "ugvwatch eval: --fusion-scenarios: unknown scene '" << name
                << "' (walls_and_cylinders, gym_static, gym_moving, outdoor_moving, cluttered_room)\n";
      return 2;
    }
    ev::FusionRun run;
    run.scene = name;
    run.seed = o.seed;
    run.scans = o.fusion_scans.size() == 1 ? o.fusion_scans[0] : o.fusion_scans[i];
    run.stride = o.fusion_stride;
    run.background = background_of(name);
    plan.runs.push_back(run);
  }
  ev::FusionSetup& setup = plan.setup;
  setup.laser_model = model;
  setup.segmentation = wiring::segmentation_params(config.segmentation);
  setup.calibration = config.calibration;
  setup.frame_size = {config.camera.width, config.camera.height};
  setup.threads = o.fusion_threads;
  plan.threshold = config.fusion.threshold;
  const std::string& vision_model = o.vision_model.empty() ? config.vision.model : o.vision_model;
  try {
    setup.svm = vision::load_svm_model(vision_model);
    setup.vision = wiring::vision_options(config.vision);
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch eval: --vision-model / vision: " << e.what() << "\n";
    return 2;
  }
  try {
    setup.sprites = sim::load_sample_sprites(o.sprite_cache);
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch eval: the fusion part needs pedestrian sprites: " << e.what()
              << " (or pass --skip-fusion)\n";
    return 1;
  }
  return 0;
}

void progress(std::string_view line) {
  std::cerr << "eval: " << line << std::endl;
}

// --held-out NAME=DIR ...: the classifiers side by side on the real recordings' held-out time
// blocks and on simulated scenes (docs/evaluation.md, "Classifiers side by side in ugvwatch eval").
// Returns the exit code of a bad argument (2) or missing data (1), else 0.
int add_held_out(const Options& o, const config::Config& config, ev::Report& report) {
  const auto real_dir = ev::real_laser_dir(o.real_dir);
  if (!real_dir) {
    std::cerr
        << "ugvwatch eval: --held-out needs the real recordings (--real-dir or UGVWATCH_REAL_LASER_DIR)\n";
    return 1;
  }
  ev::HeldOutComparisonPlan plan;
  plan.segmentation = wiring::segmentation_params(config.segmentation);
  try {
    for (const auto& arg : o.held_out) {
      const auto eq = arg.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size()) {
        std::cerr << "ugvwatch eval: --held-out: '" << arg << "' is not NAME=DIR\n";
        return 2;
      }
      plan.classifiers.push_back(
          ev::find_held_out_classifier(arg.substr(0, eq), arg.substr(eq + 1), o.held_out_blocks));
    }
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch eval: " << e.what() << "\n";
    return 2;
  }
  for (const auto& name : o.held_out_scenarios) {
    if (!ev::is_scene_name(name)) {
      std::cerr << "ugvwatch eval: --held-out-scenarios: unknown scene '" << name << "'\n";
      return 2;
    }
    plan.simulated.push_back({name, o.seed, o.held_out_sim_scans, o.held_out_sim_stride, {}});
  }
  ev::RealCorpusOptions corpus_options;
  corpus_options.blocks = o.held_out_blocks;
  corpus_options.keep_scans = true;
  const ev::RealCorpus corpus = ev::load_real_corpus(*real_dir, plan.segmentation, corpus_options, progress);
  plan.corpus = &corpus;
  const auto results = ev::compare_held_out(plan, progress);
  ev::add_held_out_comparison(report, o.out, plan, results);
  return 0;
}

int run(const Options& o) {
  const auto config = o.config.load("ugvwatch eval");
  if (!config) return 2;
  ev::LaserEvaluationPlan plan;
  plan.segmentation = wiring::segmentation_params(config->segmentation);
  plan.boosting.rounds = o.rounds;
  plan.cv = {o.folds, o.cv_seed};
  plan.real.threshold = config->laser_model.threshold;
  if (!o.skip_table2) {
    if (o.scans.size() != 1 && o.scans.size() != o.scenarios.size()) {
      std::cerr << "ugvwatch eval: --scans: give one count or one per scenario (" << o.scenarios.size()
                << ")\n";
      return 2;
    }
    for (std::size_t i = 0; i < o.scenarios.size(); ++i) {
      const std::string& name = o.scenarios[i];
      if (!ev::is_scene_name(name)) {
        std::cerr << "ugvwatch eval: --scenarios: unknown scene '" << name
                  << "' (walls_and_cylinders, gym_static, gym_moving, outdoor_moving, cluttered_room)\n";
        return 2;
      }
      plan.scenarios.push_back({name, o.seed, o.scans.size() == 1 ? o.scans[0] : o.scans[i], o.stride, {}});
    }
  }
  try {
    plan.model = laser::load_model(o.model);
    plan.model_name = o.model;
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch eval: --model: " << e.what() << "\n";
    return 1;
  }
  if (!o.skip_real) {
    plan.real_dir = ev::real_laser_dir(o.real_dir);
    if (!plan.real_dir) {
      std::cerr << "ugvwatch eval: warning: no real recordings (set --real-dir or UGVWATCH_REAL_LASER_DIR); "
                   "skipping the real-data part\n";
    }
  }
  ev::FusionEvaluationPlan fusion;
  if (!o.skip_fusion) {
    if (const int code = fusion_plan(o, *config, *plan.model, fusion); code != 0) return code;
  }
  try {
    ev::Report report;
    report.heading(1, "Evaluation");
    ev::add_laser_evaluation(report, o.out, plan, progress);
    if (!o.held_out.empty()) {
      if (const int code = add_held_out(o, *config, report); code != 0) return code;
    }
    ev::add_fusion_evaluation(report, o.out, fusion, progress);
    if (!o.skip_tracking) {
      // The daemon's tracker on the shipped laser model's humans, scored against the simulator.
      tracking::TrackingEvaluationSettings settings;
      settings.tracker = wiring::tracker_params(config->tracking);
      settings.segmentation = plan.segmentation;
      settings.human_threshold = config->laser_model.threshold;
      const auto scenarios = tracking::default_tracking_scenarios();
      tracking::add_tracking_evaluation(report, scenarios, *plan.model, settings, progress);
    }
    report.write(o.out);
    std::cout << report.markdown();
    std::cerr << "eval: wrote " << o.out << "/evaluation.md, " << report.tables().size()
              << " CSV tables and the PNG plots\n";
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

Runner add_eval(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "eval", "Paper-style evaluation: Tables 2, 7 and 8, DET plots, calibration, real-data results");
  o->config.add_to(*sub);
  sub->add_option("--out", o->out, "output directory (Markdown, CSV, PNG)")->required();
  sub->add_option("--model", o->model, "laser model tested on real data and for calibration")
      ->capture_default_str();
  sub->add_option("--real-dir", o->real_dir,
                  "directory of the real recordings; default $UGVWATCH_REAL_LASER_DIR");
  sub->add_option("--scenarios", o->scenarios, "scenarios of Table 2, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--scans", o->scans, "scans per scenario: one count, or one per scenario (comma-separated)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--stride", o->stride, "use every Nth scan of the 40 Hz stream")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--seed", o->seed,
                  "scene seed of the Table 2 and fusion scenarios (train-laser's default model uses others)")
      ->capture_default_str();
  sub->add_option("--rounds", o->rounds, "boosting rounds T")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--folds", o->folds, "cross-validation folds")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  sub->add_option("--cv-seed", o->cv_seed, "seed of the folds")->capture_default_str();
  sub->add_flag("--skip-table2", o->skip_table2, "leave out the simulated Table 2");
  sub->add_flag("--skip-real", o->skip_real, "leave out the real-data part");
  sub->add_option("--fusion-scenarios", o->fusion_scenarios,
                  "scenarios of the fusion tables, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--fusion-scans", o->fusion_scans,
                  "scan-frame pairs per fusion scenario: one count, or one per scenario (comma-separated)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--fusion-stride", o->fusion_stride,
                  "fusion: use every Nth scan of the 40 Hz stream (5: the paper's 8 Hz)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--fusion-threads", o->fusion_threads, "fusion: worker threads (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  sub->add_option(
      "--vision-model", o->vision_model,
      "SVM model of the fusion part: \"default\" or a file; default: the configuration's vision.model");
  sub->add_option("--sprite-cache", o->sprite_cache,
                  "directory where the pedestrian sprites of the camera frames are cached")
      ->capture_default_str();
  sub->add_flag("--skip-fusion", o->skip_fusion, "leave out the fusion tables and the camera calibration");
  sub->add_flag("--skip-tracking", o->skip_tracking, "leave out the tracking evaluation (CLEAR-MOT)");
  sub->add_option(
      "--held-out", o->held_out,
      "NAME=DIR: a laser classifier side by side with the others on held-out real time blocks; DIR "
      "holds block-K.* (a model of any kind trained without block K) for every block, and all.* (trained "
      "on all of them) for the simulated scenes; repeat for each classifier (tools/held-out-models)");
  sub->add_option("--held-out-blocks", o->held_out_blocks, "time blocks the real recordings are cut into")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  sub->add_option("--held-out-scenarios", o->held_out_scenarios,
                  "simulated scenes the all.* models are scored on, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--held-out-sim-scans", o->held_out_sim_scans,
                  "scans per simulated scene of the side by side")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--held-out-sim-stride", o->held_out_sim_stride, "every Nth scan of those scenes")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
