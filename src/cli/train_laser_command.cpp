// ugvwatch train-laser: builds a labelled cluster set from simulated scenarios (and optionally
// labelled recordings), prints the Table 2 cross-validation of the three feature sets and writes
// the final model.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include "config_options.hpp"
#include "subcommands.hpp"
#include "ugvwatch/evaluation/laser_training.hpp"
#include "ugvwatch/evaluation/real_corpus.hpp"
#include "ugvwatch/evaluation/real_folds.hpp"
#include "ugvwatch/evaluation/real_folds_report.hpp"
#include "ugvwatch/evaluation/cutout_dataset.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/evaluation/site_negatives.hpp"
#include "ugvwatch/wiring/laser_options.hpp"
#include "ugvwatch/evaluation/training_scenes.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/replay/laser_replay.hpp"

namespace ugvwatch::cli {

namespace {

namespace ev = ugvwatch::evaluation;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct Options {
  ConfigOptions config;
  std::vector<std::string> scenarios{"gym_static", "gym_moving", "outdoor_moving", "walls_and_cylinders"};
  std::vector<std::uint64_t> seeds{1};
  std::size_t scans = 1000;
  std::size_t stride = 4;
  std::vector<double> extra_pitch_deg{0.0};
  std::vector<double> mount_heights;
  std::vector<int> steps_per_turn{1440};
  std::string feature_set = "proposed";
  std::size_t rounds = 20;
  std::size_t folds = 2;
  std::uint64_t seed = 1;
  bool no_compare = false;
  bool self_hits = false;
  std::string labels;
  std::string recording;
  std::vector<std::string> real_scans;
  std::string real_dir;                  // the real development set (docs/evaluation.md, "Real scans")
  std::optional<double> sim_per_real;    // with --real-dir: simulated samples per real one
  std::size_t splits = 2;
  std::size_t real_folds = 0;            // with --real-dir: time blocks of the nested folds (0: none)
  std::optional<std::size_t> hold_out_block;  // with --real-dir: train without this time block
  std::size_t real_blocks = 4;                // ... of so many
  std::vector<std::string> recipes{"0:20:2", "1:20:2", "1:60:4", "3:60:4", "1:150:4", "1:150:8"};
  double target_false_per_scan = 0.05;
  std::string report;                    // with --real-folds: where the tables go (Markdown, CSV)
  std::vector<std::string> site_negatives;  // recordings of a site with nobody in view
  bool export_cutouts = false;           // write the cutout network's training set to --out instead
  laser::CutoutParams cutout;
  std::size_t point_windows = 4;
  std::string out;
};

template <typename T>
std::string joined(const std::vector<T>& values) {
  std::ostringstream out;
  for (std::size_t i = 0; i < values.size(); ++i) out << (i > 0 ? "," : "") << values[i];
  return out.str();
}

// The options as one command line, written into the model file so that the file says how it was made.
std::string command_line(const Options& o) {
  std::ostringstream out;
  out << "ugvwatch train-laser --scenarios " << joined(o.scenarios) << " --seeds " << joined(o.seeds)
      << " --scans " << o.scans << " --stride " << o.stride << " --extra-pitch-deg "
      << joined(o.extra_pitch_deg);
  if (!o.mount_heights.empty()) out << " --mount-heights " << joined(o.mount_heights);
  out << " --steps-per-turn " << joined(o.steps_per_turn) << (o.self_hits ? " --self-hits" : "")
      << " --feature-set " << o.feature_set << " --rounds " << o.rounds << " --folds " << o.folds
      << " --seed " << o.seed;
  if (!o.config.file.empty()) out << " --config " << o.config.file;
  for (const auto& s : o.config.overrides) out << " --set " << s;
  if (o.splits != 2) out << " --splits " << o.splits;
  if (!o.real_dir.empty()) out << " --real-dir " << std::filesystem::path(o.real_dir).filename().string();
  if (o.sim_per_real) out << " --sim-per-real " << *o.sim_per_real;
  if (o.real_folds > 0) {
    out << " --real-folds " << o.real_folds << " --recipes " << joined(o.recipes) << " --target-false-per-scan "
        << o.target_false_per_scan;
  }
  if (o.hold_out_block)
    out << " --hold-out-block " << *o.hold_out_block << " --real-blocks " << o.real_blocks;
  for (const auto& d : o.site_negatives) out << " --site-negatives " << std::filesystem::path(d).filename().string();
  if (!o.labels.empty()) out << " --labels " << o.labels;
  if (!o.recording.empty()) out << " --recording " << o.recording;
  for (const auto& r : o.real_scans) out << " --real-scans " << r;
  if (o.export_cutouts) {
    out << " --export-cutouts --cutout-width-m " << o.cutout.width_m << " --cutout-depth-m " << o.cutout.depth_m
        << " --cutout-points " << o.cutout.points << " --point-windows " << o.point_windows;
  }
  out << " --out " << std::filesystem::path(o.out).filename().string();
  return out.str();
}

// The model format ignores lines starting with '#' after its first line.
void save_with_provenance(const std::string& path, const laser::Model& model, const std::string& command) {
  std::ostringstream body;
  laser::write_model(body, model);
  const std::string text = body.str();
  const auto first_line_end = text.find('\n') + 1;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text.substr(0, first_line_end) << "# " << command << "\n" << text.substr(first_line_end);
  out.flush();
  if (!out) throw std::runtime_error(path + ": cannot write the model");
}

void progress(std::string_view line) {
  std::cerr << "train-laser: " << line << std::endl;
}

// Every combination of scene, seed, mounting height, extra pitch and scanner resolution is one run;
// the seed of a run is distinct per combination (and per position in --scenarios, so that naming a
// scene twice doubles its share with new scenes) so that no two runs render the same scene.
std::optional<std::vector<ev::ScenarioRun>> make_runs(const Options& o) {
  std::vector<ev::ScenarioRun> runs;
  const std::vector<std::optional<double>> heights = [&] {
    std::vector<std::optional<double>> h;
    if (o.mount_heights.empty()) h.emplace_back();
    for (double m : o.mount_heights) h.emplace_back(m);
    return h;
  }();
  for (std::size_t scene = 0; scene < o.scenarios.size(); ++scene) {
    const std::string& name = o.scenarios[scene];
    if (!ev::is_scene_name(name)) {
      std::cerr << "ugvwatch train-laser: --scenarios: unknown scene '" << name
                << "' (walls_and_cylinders, gym_static, gym_moving, outdoor_moving, cluttered_room)\n";
      return std::nullopt;
    }
    std::uint64_t variant = 0;
    for (const auto& height : heights) {
      for (double pitch : o.extra_pitch_deg) {
        for (int steps : o.steps_per_turn) {
          for (std::uint64_t seed : o.seeds) {
            ev::ScenarioRun run;
            run.scene = name;
            run.seed = seed + 1000 * variant + 100000 * scene;
            run.scans = o.scans;
            run.stride = o.stride;
            run.variation.extra_pitch_rad = pitch * kRadPerDeg;
            run.variation.mount_height_m = height;
            run.variation.self_hits = o.self_hits;
            if (steps != 1440) {
              // The same 270 deg field of view at another angular step.
              ev::ScannerModel scanner;
              scanner.steps_per_turn = steps;
              scanner.beam_count = static_cast<std::size_t>(steps) * 3 / 4;
              run.variation.scanner = scanner;
            }
            runs.push_back(run);
          }
          ++variant;
        }
      }
    }
  }
  return runs;
}

std::optional<ev::LabelledRecording> load_recording(const Options& o) {
  const ev::LabelFile labels = ev::read_label_file(o.labels);
  for (const auto& e : labels.errors) std::cerr << "ugvwatch train-laser: skipped: " << e << "\n";
  ev::LabelledRecording rec;
  rec.name = o.recording;
  rec.labels = labels.scans;
  auto replay = replay::LaserReplay::open(o.recording);
  if (!replay) {
    std::cerr << "ugvwatch train-laser: --recording " << o.recording << ": " << replay.error().message
              << "\n";
    return std::nullopt;
  }
  while (const Scan* scan = replay.value().next_scan()) rec.scans.push_back(*scan);
  return rec;
}

std::optional<ev::RealTrainingRecipe> parse_recipe(const std::string& text) {
  ev::RealTrainingRecipe r;
  char colon1 = 0, colon2 = 0;
  std::istringstream in(text);
  if (!(in >> r.sim_per_real >> colon1 >> r.rounds >> colon2 >> r.splits) || colon1 != ':' || colon2 != ':' ||
      !in.eof() || r.sim_per_real < 0 || r.rounds == 0 || r.splits == 0) {
    return std::nullopt;
  }
  return r;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

// A site's "empty" recording: its fixed clutter as negatives, at most kSiteScans scans of it spread
// over the recording (a standing vehicle's scans repeat one another), what moved left out and reported.
constexpr std::size_t kSiteScans = 300;
std::optional<ev::SiteNegatives> load_site_negatives(const std::string& dir, const laser::SegmentationParams& segmentation,
                                                     std::uint32_t run) {
  auto replay = replay::LaserReplay::open(dir);
  if (!replay) {
    std::cerr << "ugvwatch train-laser: --site-negatives " << dir << ": " << replay.error().message << "\n";
    return std::nullopt;
  }
  std::vector<Scan> all;
  while (const Scan* scan = replay.value().next_scan()) all.push_back(*scan);
  if (all.empty()) {
    std::cerr << "ugvwatch train-laser: --site-negatives " << dir << ": the recording holds no scans\n";
    return std::nullopt;
  }
  // The clutter map sees every scan; the negatives are taken from an even subset.
  auto mined = ev::mine_site_negatives(all, segmentation, {}, run);
  ev::SiteNegatives kept;
  kept.scans = mined.scans;
  kept.clusters = mined.clusters;
  kept.left_out = mined.left_out;
  const std::size_t step = std::max<std::size_t>(1, all.size() / kSiteScans);
  for (std::size_t i = 0; i < mined.negatives.size(); ++i) {
    if (mined.negatives.origins()[i].scan % step != 0) continue;
    kept.negatives.add(mined.negatives.basis(i), mined.negatives.distance_m(i), mined.negatives.context(i),
                       -1, mined.negatives.origins()[i]);
  }
  progress(fmt::format("site {}: {} scans, {} clusters: {} fixed clutter ({} kept as negatives, every {} scan), {} "
                       "left out because they moved or were seldom there",
                       dir, kept.scans, kept.clusters, mined.negatives.size(), kept.negatives.size(),
                       step == 1 ? std::string("") : std::to_string(step) + "th", kept.left_out));
  if (kept.left_out > kept.clusters / 10) {
    std::cerr << "ugvwatch train-laser: --site-negatives " << dir << ": " << kept.left_out << " of " << kept.clusters
              << " clusters moved: was someone in view, or did the vehicle drive? (record it standing, nobody in "
                 "view)\n";
  }
  return kept;
}

// --real-dir: the simulated runs and the real development set; with --real-folds the recipe and
// threshold are chosen by nested run/time folds first (docs/evaluation.md, "Real scans").
int run_with_real(const Options& o, const ev::LaserTrainingPlan& plan) {
  std::vector<ev::RealTrainingRecipe> recipes;
  for (const auto& text : o.recipes) {
    const auto r = parse_recipe(text);
    if (!r) {
      std::cerr << "ugvwatch train-laser: --recipes: '" << text << "' is not SIM_PER_REAL:ROUNDS:SPLITS\n";
      return 2;
    }
    recipes.push_back(*r);
  }
  const ev::LaserDataset simulated = ev::build_simulated_dataset(plan.runs, plan.segmentation, progress);
  ev::RealCorpusOptions corpus_options;
  if (o.real_folds > 0) corpus_options.blocks = o.real_folds;
  if (o.hold_out_block) corpus_options.blocks = o.real_blocks;
  const ev::RealCorpus corpus = ev::load_real_corpus(o.real_dir, plan.segmentation, corpus_options, progress);
  for (const auto& e : corpus.errors) std::cerr << "ugvwatch train-laser: skipped: " << e << "\n";

  ev::RealTrainingRecipe recipe{0.0, o.rounds, o.splits};
  std::optional<double> threshold;
  // --hold-out-block: one model of a held-out comparison (ugvwatch eval --held-out), blind to that
  // stretch of every recording.
  const ev::BlockFilter blocks =
      o.hold_out_block ? ev::BlockFilter::all_but({*o.hold_out_block}) : ev::BlockFilter{};
  const ev::LaserDataset real = ev::real_training_set(corpus, blocks);
  if (o.real_folds > 0) {
    ev::RealFoldsPlan folds;
    folds.simulated = &simulated;
    folds.corpus = &corpus;
    folds.recipes = recipes;
    folds.target_false_per_scan = o.target_false_per_scan;
    folds.feature_set = plan.feature_set;
    folds.seed = plan.seed;
    const auto result = ev::run_real_folds(folds, progress);
    const auto held_out = ev::real_folds_table(result, o.target_false_per_scan);
    const auto choice = ev::real_recipes_table(result, o.target_false_per_scan);
    std::cout << ev::to_markdown(held_out) << "\n" << ev::to_markdown(choice) << "\n";
    if (!o.report.empty()) {
      std::filesystem::create_directories(o.report);
      write_text(std::filesystem::path(o.report) / "real_folds.md", ev::to_markdown(held_out) + "\n" + ev::to_markdown(choice));
      write_text(std::filesystem::path(o.report) / (held_out.name + ".csv"), ev::to_csv(held_out));
      write_text(std::filesystem::path(o.report) / (choice.name + ".csv"), ev::to_csv(choice));
      ev::write_real_det_plot(std::filesystem::path(o.report) / "det_real_folds.png", result);
    }
    recipe = result.chosen;
    threshold = result.threshold;
    if (!o.report.empty()) {
      // The operating point and what it gave on the held-out blocks, for tools/evaluate to write
      // next to laser_model.threshold in the shipped configuration.
      const auto all = ev::held_out_totals(result);
      write_text(std::filesystem::path(o.report) / "operating_point.txt",
                 fmt::format("threshold={:.3f}\nfound={:.3f}\nlegs={}\nfalse_per_scan={:.3f}\nempty_scans={}\nrecipe={}\n",
                             result.threshold, all.found_share(), all.legs, all.false_per_scan(), all.empty_scans,
                             result.chosen.name()));
    }
  } else {
    recipe.sim_per_real = o.sim_per_real.value_or(real.size() > 0 ? static_cast<double>(simulated.size()) /
                                                                        static_cast<double>(real.size())
                                                                  : 0.0);
  }
  ev::LaserDataset training = real;
  for (std::size_t i = 0; i < o.site_negatives.size(); ++i) {
    auto site = load_site_negatives(o.site_negatives[i], plan.segmentation, static_cast<std::uint32_t>(i));
    if (!site) return 1;
    training.append(site->negatives, 1u << 24);
  }
  progress(fmt::format("training {} on {} simulated and {} real clusters", recipe.name(), simulated.size(),
                       training.size()));
  // The simulated share is counted against the development set, so that site negatives add to it.
  if (training.size() > real.size() && real.size() > 0)
    recipe.sim_per_real *= static_cast<double>(real.size()) / static_cast<double>(training.size());
  const laser::Model model = ev::train_recipe(simulated, training, recipe, plan.feature_set, plan.seed);
  std::string command = command_line(o);
  command += "\n# recipe: " + recipe.name();
  if (threshold) command += fmt::format("\n# operating point (nested time folds): laser_model.threshold = {:.3f}", *threshold);
  save_with_provenance(o.out, model, command);
  if (!(laser::load_model(o.out) == model)) throw std::runtime_error(o.out + ": written model reads back different");
  std::cout << "model: " << o.out << " (" << recipe.name() << ", " << model.used_features().count()
            << " features used, Platt A " << model.platt().a << " B " << model.platt().b << ")";
  if (threshold) std::cout << fmt::format("; threshold {:.3f}", *threshold);
  std::cout << "\n";
  return 0;
}

// --export-cutouts: the clusters training would see, as range-profile windows for the cutout
// network's trainer (tools/train-laser-cnn); real clusters carry their time block, so that the
// trainer and tools/daemon-folds can hold blocks out.
int run_export(const Options& o, const ev::LaserTrainingPlan& plan) {
  if (!o.recording.empty() || !o.real_scans.empty() || !o.site_negatives.empty()) {
    std::cerr << "ugvwatch train-laser: --export-cutouts takes the simulated runs and --real-dir only\n";
    return 2;
  }
  ev::CutoutWriter writer(o.out, o.cutout, o.point_windows, command_line(o));
  (void)ev::build_simulated_dataset(
      plan.runs, plan.segmentation, progress,
      [&](const Scan& scan, const laser::Cluster& c, int label, ev::SampleOrigin origin) {
        writer.add(scan, c, label, {ev::CutoutSource::simulated, 255, false, origin.run, origin.scan});
      });
  const std::size_t simulated = writer.records();
  const std::size_t simulated_humans = writer.positives();
  if (!o.real_dir.empty()) {
    ev::RealCorpusOptions corpus_options;
    if (o.real_folds > 0) corpus_options.blocks = o.real_folds;
    std::vector<std::string> names;
    std::uint32_t scan_of_recording = 0;
    const Scan* last_scan = nullptr;
    corpus_options.observe = [&](const std::string& recording, std::size_t block, const Scan& scan,
                                 const laser::Cluster& c, const ev::RealClusterSample& sample) {
      if (sample.label == 0) return;  // unknown: never trained on
      auto it = std::find(names.begin(), names.end(), recording);
      if (it == names.end()) it = names.insert(names.end(), recording);
      if (&scan != last_scan) {  // the corpus calls once per cluster, scan after scan
        ++scan_of_recording;
        last_scan = &scan;
      }
      writer.add(scan, c, sample.label,
                 {ev::CutoutSource::real, static_cast<std::uint8_t>(block), sample.in_arc,
                  static_cast<std::uint32_t>(it - names.begin()), scan_of_recording});
    };
    const ev::RealCorpus corpus = ev::load_real_corpus(o.real_dir, plan.segmentation, corpus_options, progress);
    for (const auto& e : corpus.errors) std::cerr << "ugvwatch train-laser: skipped: " << e << "\n";
  }
  writer.close();
  std::cout << "cutouts: " << o.out << ": " << simulated << " simulated clusters (" << simulated_humans
            << " human), " << writer.records() - simulated << " real (" << writer.positives() - simulated_humans
            << " person), " << writer.record_bytes() << " bytes each\n";
  return 0;
}

int run(const Options& o) {
  const auto feature_set = laser::parse_feature_set(o.feature_set);
  if (!feature_set) {
    std::cerr << "ugvwatch train-laser: --feature-set: unknown set '" << o.feature_set
              << "' (basis, basis_dist, proposed, proposed_context)\n";
    return 2;
  }
  if (!o.recording.empty() && o.labels.empty()) {
    std::cerr << "ugvwatch train-laser: --recording needs --labels\n";
    return 2;
  }
  const auto config = o.config.load("ugvwatch train-laser");
  if (!config) return 2;
  auto runs = make_runs(o);
  if (!runs) return 2;

  ev::LaserTrainingPlan plan;
  plan.runs = std::move(*runs);
  plan.segmentation = wiring::segmentation_params(config->segmentation);
  plan.feature_set = *feature_set;
  plan.boosting.rounds = o.rounds;
  plan.folds = o.folds;
  plan.seed = o.seed;
  plan.compare_feature_sets = !o.no_compare;
  plan.boosting.splits_per_learner = o.splits;
  if (o.hold_out_block &&
      (o.real_dir.empty() || o.real_folds > 0 || o.export_cutouts || *o.hold_out_block >= o.real_blocks)) {
    std::cerr << "ugvwatch train-laser: --hold-out-block K needs --real-dir, K below --real-blocks ("
              << o.real_blocks
              << "), no --real-folds (the nested folds hold out every block in turn) and no --export-cutouts "
                 "(its windows carry their blocks: tools/train-laser-cnn --hold-out-block)\n";
    return 2;
  }
  if (o.export_cutouts) {
    if (const auto problem = o.cutout.problem(); !problem.empty()) {
      std::cerr << "ugvwatch train-laser: " << problem << "\n";
      return 2;
    }
    try {
      return run_export(o, plan);
    } catch (const std::exception& e) {
      std::cerr << "ugvwatch train-laser: " << e.what() << "\n";
      return 1;
    }
  }
  if (!o.real_dir.empty()) {
    if (!o.recording.empty() || !o.real_scans.empty()) {
      std::cerr << "ugvwatch train-laser: --real-dir takes the whole development set: it does not go with "
                   "--recording or --real-scans\n";
      return 2;
    }
    try {
      return run_with_real(o, plan);
    } catch (const std::exception& e) {
      std::cerr << "ugvwatch train-laser: " << e.what() << "\n";
      return 1;
    }
  }
  if (o.real_folds > 0 || o.sim_per_real || !o.site_negatives.empty()) {
    std::cerr << "ugvwatch train-laser: --real-folds, --sim-per-real and --site-negatives need --real-dir\n";
    return 2;
  }
  try {
    if (!o.recording.empty()) {
      auto rec = load_recording(o);
      if (!rec) return 1;
      plan.recordings.push_back(std::move(*rec));
    }
    for (const auto& path : o.real_scans) {
      const ev::RealScanFile file = ev::read_real_scans(path);
      for (const auto& e : file.errors) std::cerr << "ugvwatch train-laser: skipped: " << e << "\n";
      if (o.labels.empty()) {
        plan.recordings.push_back(ev::recording_from_extracted(file, ev::people_only_arc()));
      } else {
        const ev::LabelFile labels = ev::read_label_file(o.labels);
        for (const auto& e : labels.errors) std::cerr << "ugvwatch train-laser: skipped: " << e << "\n";
        ev::LabelledRecording rec{path, {}, labels.scans};
        for (const auto& s : file.scans) rec.scans.push_back(s.scan);
        plan.recordings.push_back(std::move(rec));
      }
    }
    const ev::LaserTrainingResult result = ev::train_laser(plan, progress);
    if (plan.compare_feature_sets) {
      std::cout << ev::to_markdown(ev::table2("train_laser_cv", "Cross-validation on the training set",
                                              result.comparison, std::nullopt))
                << "\n";
    }
    save_with_provenance(o.out, result.model, command_line(o));
    if (!(laser::load_model(o.out) == result.model))
      throw std::runtime_error(o.out + ": written model reads back different");
    const auto& platt = result.model.platt();
    std::cout << "model: " << o.out << " (" << laser::to_string(result.model.feature_set()) << ", "
              << result.model.classifier().learners().size() << " rounds, "
              << result.model.used_features().count() << " features used, Platt A " << platt.a << " B "
              << platt.b << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "ugvwatch train-laser: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

Runner add_train_laser(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand("train-laser",
                                 "Train the laser classifier (Real AdaBoost) on simulated and labelled data");
  o->config.add_to(*sub);
  sub->add_option("--scenarios", o->scenarios, "simulated scenarios, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--seeds", o->seeds, "scene seeds, comma-separated: one run per seed")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--scans", o->scans, "scans per run")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--stride", o->stride, "use every Nth scan of the 40 Hz stream")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--extra-pitch-deg", o->extra_pitch_deg,
                  "extra mounting pitch per run variant, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(-10.0, 10.0))
      ->capture_default_str();
  sub->add_option("--mount-heights", o->mount_heights,
                  "scan-plane heights (m) per run variant; default: the scenario's")
      ->delimiter(',')
      ->check(CLI::Range(0.1, 2.0));
  sub->add_option("--steps-per-turn", o->steps_per_turn,
                  "scanner resolutions (steps per 360 deg) per run variant")
      ->delimiter(',')
      ->check(CLI::Range(256, 8192))
      ->capture_default_str();
  sub->add_option(
         "--feature-set", o->feature_set,
         "basis, basis_dist, proposed or proposed_context (proposed + the cluster's context in its scan)")
      ->capture_default_str();
  sub->add_option("--rounds", o->rounds, "boosting rounds T")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--folds", o->folds, "cross-validation folds")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of the folds and of the calibration split")->capture_default_str();
  sub->add_flag("--self-hits", o->self_hits,
                "add the robot's own structure at the edges of the field of view");
  sub->add_flag("--no-compare", o->no_compare, "skip the cross-validation of the three feature sets");
  sub->add_option("--labels", o->labels, "label file (JSON lines) for --recording or --real-scans")
      ->check(CLI::ExistingFile);
  sub->add_option("--recording", o->recording, "recording directory with labelled scans (needs --labels)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--real-scans", o->real_scans,
                  "JSON-lines scan file (.jsonl or .jsonl.gz); without --labels its \"legs\" are the labels")
      ->check(CLI::ExistingFile);
  sub->add_option("--splits", o->splits, "splits per boosted tree (paper: 2)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub->add_option("--real-dir", o->real_dir,
                  "the real development set: *_extracted and negative_* JSON-lines files (docs/evaluation.md)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--sim-per-real", o->sim_per_real,
                  "with --real-dir: simulated clusters per real one (default: all simulated clusters)")
      ->check(CLI::Range(0.0, 1000.0));
  sub->add_option("--real-folds", o->real_folds,
                  "with --real-dir: choose the recipe and threshold by nested folds over this many time blocks")
      ->check(CLI::Range(3, 20));
  sub->add_option(
      "--hold-out-block", o->hold_out_block,
      "with --real-dir: train without this time block of every real recording (0-based), for ugvwatch "
      "eval --held-out");
  sub->add_option("--real-blocks", o->real_blocks,
                  "with --hold-out-block: time blocks the recordings are cut into")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  sub->add_option("--recipes", o->recipes, "with --real-folds: SIM_PER_REAL:ROUNDS:SPLITS candidates")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--target-false-per-scan", o->target_false_per_scan,
                  "with --real-folds: the operating point, false humans per empty-room scan")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  sub->add_option("--site-negatives", o->site_negatives,
                  "with --real-dir: recordings of a site with nobody in view (ugvwatch record); its fixed clutter "
                  "becomes negatives, what moves is left out (README, Deploying at a new site)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--report", o->report, "with --real-folds: directory for the tables (Markdown, CSV) and DET plot");
  sub->add_flag("--export-cutouts", o->export_cutouts,
                "write the cutout network's training set (the simulated runs and --real-dir) to --out instead of "
                "training; tools/train-laser-cnn trains on it (docs/laser.md)");
  sub->add_option("--cutout-width-m", o->cutout.width_m, "with --export-cutouts: window width at the cluster's range")
      ->capture_default_str();
  sub->add_option("--cutout-depth-m", o->cutout.depth_m, "with --export-cutouts: ranges clipped to centre +- this")
      ->capture_default_str();
  sub->add_option("--cutout-points", o->cutout.points, "with --export-cutouts: samples across the window")
      ->capture_default_str();
  sub->add_option("--point-windows", o->point_windows,
                  "with --export-cutouts: windows centred on readings of each cluster (per-point form)")
      ->check(CLI::Range(0, 255))
      ->capture_default_str();
  sub->add_option("--out", o->out, "model file to write")->required();
  return [o] { return run(*o); };
}

}  // namespace ugvwatch::cli
