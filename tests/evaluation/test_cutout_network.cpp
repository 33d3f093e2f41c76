// The cutout network end to end: windows exported by the C++ side, a tiny network trained on them
// by tools/train-laser-cnn (PyTorch), and the daemon's inference (OpenCV dnn) on the trainer's own
// inputs. Training runs for real, on a few simulated scans, twice, to show it is deterministic.
#include <array>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "support/child_process.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/cutout_dataset.hpp"
#include "ugvwatch/evaluation/laser_dataset.hpp"
#include "ugvwatch/laser/classifier.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/sim/scenarios.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using ugvwatch::testing::TempDir;

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_all(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// A few simulated scans of the gymnasium with people, as the trainer's input.
std::filesystem::path export_cutouts(const std::filesystem::path& dir) {
  const auto path = dir / "train.cut";
  evaluation::CutoutWriter writer(path, laser::CutoutParams{}, 2, "test");
  const std::vector<evaluation::ScenarioRun> runs{{"gym_moving", 3, 40, 4, {}}, {"cluttered_room", 4, 40, 4, {}}};
  (void)evaluation::build_simulated_dataset(
      runs, laser::SegmentationParams{}, {},
      [&](const Scan& scan, const laser::Cluster& c, int label, evaluation::SampleOrigin o) {
        writer.add(scan, c, label, {evaluation::CutoutSource::simulated, 255, false, o.run, o.scan});
      });
  writer.close();
  REQUIRE(writer.positives() > 20);
  REQUIRE(writer.records() > writer.positives() + 100);
  return path;
}

struct Trained {
  int exit_code = -1;
  nlohmann::json report;
  std::string err;
};

Trained train(const std::filesystem::path& data, const std::filesystem::path& out, const std::string& form,
              const std::filesystem::path& reference) {
  testing::ChildProcess trainer({UGVWATCH_SOURCE_DIR "/tools/train-laser-cnn", "--data", data.string(), "--out",
                                 out.string(), "--form", form, "--epochs", "8", "--width", "8", "--threads", "1",
                                 "--reference", reference.string()});
  REQUIRE(trainer.started());
  Trained t;
  t.exit_code = trainer.finish(300s);
  t.err = trainer.err();
  if (t.exit_code == 0) t.report = nlohmann::json::parse(trainer.out());
  return t;
}

// The daemon's outputs on the reference windows equal the trainer's.
void check_reference(laser::CnnModel& model, const std::filesystem::path& reference) {
  const auto ref = nlohmann::json::parse(read_all(reference));
  const auto& windows = ref.at("windows");
  const auto& outputs = ref.at("outputs");
  REQUIRE(windows.size() == outputs.size());
  REQUIRE(windows.size() >= 32);
  std::vector<float> flat;
  for (const auto& w : windows)
    for (const auto& v : w) flat.push_back(v.get<float>());
  std::vector<float> out(windows.size() * model.outputs());
  model.run(flat, windows.size(), out);
  double worst = 0.0;
  for (std::size_t i = 0; i < windows.size(); ++i)
    for (std::size_t k = 0; k < model.outputs(); ++k)
      worst = std::max(worst, std::abs(out[i * model.outputs() + k] - outputs[i][k].get<double>()));
  CHECK(worst <= 1e-5);
}

// Simulated scans written as if they were real ones cut into four time blocks (block = scan % 4),
// so that the per-block counts are known to the test.
struct BlockCutouts {
  std::filesystem::path path;
  std::array<std::size_t, 4> records{}, positives{};
};

BlockCutouts export_block_cutouts(const std::filesystem::path& dir) {
  BlockCutouts out;
  out.path = dir / "blocks.cut";
  evaluation::CutoutWriter writer(out.path, laser::CutoutParams{}, 2, "test");
  const std::vector<evaluation::ScenarioRun> runs{{"gym_moving", 3, 40, 4, {}},
                                                  {"cluttered_room", 4, 40, 4, {}}};
  (void)evaluation::build_simulated_dataset(
      runs, laser::SegmentationParams{}, {},
      [&](const Scan& scan, const laser::Cluster& c, int label, evaluation::SampleOrigin o) {
        const auto block = static_cast<std::uint8_t>(o.scan % 4);
        ++out.records[block];
        if (label > 0) ++out.positives[block];
        writer.add(scan, c, label, {evaluation::CutoutSource::real, block, true, o.run, o.scan});
      });
  writer.close();
  for (const auto p : out.positives) REQUIRE(p > 0);
  return out;
}

}  // namespace

TEST_CASE("A tiny cutout network trains deterministically, converges, and runs the same in C++") {
  TempDir dir;
  const auto data = export_cutouts(dir.path());
  for (const std::string form : {"cluster", "point"}) {
    INFO(form);
    // Two runs into two directories, under the same file names (the model quotes its command).
    for (const char* run : {"1", "2"}) std::filesystem::create_directories(dir.path() / run);
    const auto model_path = dir.path() / "1" / (form + ".cnn");
    const auto reference = dir.path() / "1" / "reference.json";
    const auto first = train(data, model_path, form, reference);
    INFO(first.err);
    REQUIRE(first.exit_code == 0);
    const auto second = train(data, dir.path() / "2" / (form + ".cnn"), form, dir.path() / "2" / "reference.json");
    REQUIRE(second.exit_code == 0);
    CHECK(read_all(model_path) == read_all(dir.path() / "2" / (form + ".cnn")));
    const auto losses = first.report.at("losses").get<std::vector<double>>();
    REQUIRE(losses.size() == 8);
    CHECK(losses.back() < 0.8 * losses.front());
    CHECK(first.report.at("onnx_bytes").get<std::size_t>() < 1'000'000);

    const auto loaded = laser::load_classifier(model_path);
    REQUIRE(std::holds_alternative<laser::CnnModel>(loaded));
    auto model = std::get<laser::CnnModel>(loaded);
    CHECK(laser::classifier_kind(loaded) == "cnn-" + form);
    CHECK(model.info().cutout == laser::CutoutParams{});
    CHECK_THAT(model.info().trainer, Catch::Contains("tools/train-laser-cnn") && Catch::Contains("--form " + form));
    check_reference(model, reference);

    // Through the detector, a scan of the gymnasium scores every cluster, and people higher.
    sim::SceneSimulator simulator(sim::make_scenario(sim::ScenarioKind::gym_moving, 9), 9);
    laser::LaserDetector detector(loaded);
    const auto scan = simulator.scan_at(2'000'000'000);
    const auto detections = detector.detect(scan.scan);
    REQUIRE(!detections.empty());
    for (const auto& d : detections) {
      CHECK(std::isfinite(d.score));
      CHECK(d.probability == Approx(model.info().platt.probability(d.score)));
    }
  }
}

TEST_CASE("The cutout trainer leaves out every block it is told to, and reports on each") {
  TempDir dir;
  const auto cutouts = export_block_cutouts(dir.path());
  const auto& data = cutouts.path;
  const auto& records = cutouts.records;
  const auto& positives = cutouts.positives;

  testing::ChildProcess trainer({UGVWATCH_SOURCE_DIR "/tools/train-laser-cnn", "--data", data.string(),
                                 "--out", (dir.path() / "without-0-2.cnn").string(), "--epochs", "2",
                                 "--width", "8", "--threads", "1", "--hold-out-block", "0",
                                 "--hold-out-block", "2"});
  REQUIRE(trainer.started());
  const int exit_code = trainer.finish(300s);
  INFO(trainer.err());
  REQUIRE(exit_code == 0);
  const auto report = nlohmann::json::parse(trainer.out());
  // Trained on blocks 1 and 3 only (the cluster form: one window per cluster).
  CHECK(report.at("windows").get<std::size_t>() == records[1] + records[3]);
  CHECK(report.at("positives").get<std::size_t>() == positives[1] + positives[3]);
  const auto& held = report.at("held_out_blocks");
  CHECK(held.size() == 2);
  CHECK(held.at("0").at("positives").get<std::size_t>() == positives[0]);
  CHECK(held.at("2").at("positives").get<std::size_t>() == positives[2]);
  CHECK(report.at("held_out") == held.at("0"));
}

TEST_CASE(
    "tools/cnn-inner-folds trains each pair of blocks once, chooses per outer block, and reuses its work") {
  TempDir dir;
  const auto cutouts = export_block_cutouts(dir.path());
  const auto work = dir.path() / "inner";
  const auto run = [&](std::vector<std::string> recipes) {
    std::vector<std::string> argv{UGVWATCH_SOURCE_DIR "/tools/cnn-inner-folds",
                                  "--data",
                                  cutouts.path.string(),
                                  "--work",
                                  work.string(),
                                  "--jobs",
                                  "2"};
    for (auto& r : recipes) {
      argv.push_back("--recipe");
      argv.push_back(std::move(r));
    }
    testing::ChildProcess tool(argv);
    REQUIRE(tool.started());
    const int code = tool.finish(300s);
    return std::tuple{code, tool.out(), tool.err()};
  };
  const std::vector<std::string> recipes{"wide=--epochs 2 --width 8 --threads 1",
                                         "narrow=--epochs 1 --width 2 --threads 1"};
  const auto [code, out, err] = run(recipes);
  INFO(err);
  REQUIRE(code == 0);

  // Four blocks: six pairs per recipe, each network reported on both blocks it did not see.
  std::map<std::string, std::filesystem::file_time_type> trained;
  for (const std::string name : {"wide", "narrow"})
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const auto base = work / name / ("without-" + std::to_string(i) + "-" + std::to_string(j));
        const auto report = nlohmann::json::parse(read_all(base.string() + ".json"));
        const auto& held = report.at("held_out_blocks");
        CHECK(held.size() == 2);
        CHECK(held.at(std::to_string(i)).at("positives").get<std::size_t>() == cutouts.positives[i]);
        CHECK(held.at(std::to_string(j)).at("positives").get<std::size_t>() == cutouts.positives[j]);
        trained[base.string()] = std::filesystem::last_write_time(base.string() + ".cnn");
      }
  CHECK(trained.size() == 12);
  // One row per outer block, and a choice among the recipes for each.
  const auto chosen_at = out.find("chosen: ");
  REQUIRE(chosen_at != std::string::npos);
  std::istringstream choices(out.substr(chosen_at + 8));
  for (int k = 0; k < 4; ++k) {
    std::string choice;
    choices >> choice;
    INFO(choice);
    CHECK((choice == std::to_string(k) + "=wide" || choice == std::to_string(k) + "=narrow"));
  }

  // Run again: nothing is retrained, and the table is the same.
  const auto [again_code, again_out, again_err] = run(recipes);
  CHECK(again_code == 0);
  CHECK(again_out == out);
  for (const auto& [base, stamp] : trained) CHECK(std::filesystem::last_write_time(base + ".cnn") == stamp);

  const auto [bad_code, bad_out, bad_err] = run({"no-equals-sign"});
  CHECK(bad_code != 0);
  CHECK_THAT(bad_err, Catch::Contains("--recipe 'no-equals-sign'"));
}

TEST_CASE("A wrong or corrupt cutout model file is refused with an error naming what is wrong") {
  TempDir dir;
  const auto data = export_cutouts(dir.path());
  const auto good = dir.path() / "good.cnn";
  REQUIRE(train(data, good, "cluster", dir.path() / "ref.json").exit_code == 0);
  const std::string bytes = read_all(good);
  const auto onnx_at = bytes.find("onnx_bytes ");
  REQUIRE(onnx_at != std::string::npos);
  const auto body = bytes.find('\n', onnx_at) + 1;

  const auto refused = [&](const std::string& content) -> std::string {
    const auto p = dir.path() / "bad.cnn";
    write_all(p, content);
    try {
      (void)laser::load_classifier(p);
    } catch (const laser::ModelFileError& e) {
      return e.what();
    }
    return "accepted";
  };
  CHECK_THAT(refused(bytes.substr(0, bytes.size() - 100)), Catch::Contains("truncated"));
  CHECK_THAT(refused(bytes + "x"), Catch::Contains("bytes after the network"));
  std::string garbage = bytes;
  for (std::size_t i = body; i < garbage.size(); i += 7) garbage[i] = static_cast<char>(garbage[i] ^ 0x5a);
  CHECK_THAT(refused(garbage), Catch::Contains("network"));
  std::string point = bytes;
  point.replace(point.find("form cluster"), 12, "form point  ");
  CHECK_THAT(refused(point), Catch::Contains("the point form needs 3 per window") || Catch::Contains("form"));
  std::string bad_form = bytes;
  bad_form.replace(bad_form.find("form cluster"), 12, "form circles");
  CHECK_THAT(refused(bad_form), Catch::Contains(":2:") && Catch::Contains("form"));
  std::string no_platt = bytes;
  no_platt.erase(no_platt.find("platt_a"), no_platt.find('\n', no_platt.find("platt_a")) - no_platt.find("platt_a") + 1);
  CHECK_THAT(refused(no_platt), Catch::Contains("platt_a"));
  CHECK_THAT(refused("ugvwatch-laser-cnn 2\n"), Catch::Contains("version"));
  CHECK_THAT(refused("hello\n"), Catch::Contains("not a laser model"));
  CHECK_THAT(refused(""), Catch::Contains("not a laser model"));
  std::string huge = bytes.substr(0, onnx_at) + "onnx_bytes 999999999999\n";
  CHECK_THAT(refused(huge), Catch::Contains("outside"));
}
