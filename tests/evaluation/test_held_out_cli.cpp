// The side by side as a user runs it: `ugvwatch train-laser --hold-out-block K` makes a model blind
// to one time block of the real recordings, and `ugvwatch eval --held-out NAME=DIR` sets such
// models side by side.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/child_process.hpp"
#include "support/real_laser_dir.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"

using ugvwatch::testing::TempDir;

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using ugvwatch::testing::ChildProcess;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Run {
  int exit_code = -1;
  std::string out, err;
};

Run run_cli(const std::vector<std::string>& args) {
  // Copied from a std::string: inserting the literal itself draws a false stringop-overread warning
  // from GCC 12 for some lengths of the build tree's path.
  static const std::string cli = UGVWATCH_CLI_PATH;
  std::vector<std::string> argv{cli};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess p(argv);
  REQUIRE(p.started());
  Run r;
  r.exit_code = p.finish(240s);
  r.out = p.out();
  r.err = p.err();
  return r;
}

// "training sim 1:1, T = 20, 2 splits on 120 simulated and 17704 real clusters" -> 17704
long real_clusters(const std::string& err) {
  // A plain search: <regex> draws a false maybe-uninitialized warning from GCC 12 under the sanitizers.
  const char* at = std::strstr(err.c_str(), "simulated and ");
  if (at == nullptr) return -1;
  return std::strtol(at + std::strlen("simulated and "), nullptr, 10);
}

}  // namespace

TEST_CASE(
    "train-laser --hold-out-block trains blind to a time block and eval --held-out sets models side by side",
    "[evaluation][held-out][cli]") {
  const auto real = ugvwatch::testing::real_laser_test_dir().value_or(std::filesystem::path{});
  if (real.empty()) {
    WARN("real laser recordings not found: set UGVWATCH_REAL_LASER_DIR; test skipped");
    return;
  }
  const TempDir dir;
  const std::vector<std::string> sim{
      "--scenarios", "gym_static",  "--seeds",        "1",    "--scans",     "4", "--stride", "10",
      "--real-dir",  real.string(), "--sim-per-real", "0.01", "--no-compare"};
  const auto with = [&](std::vector<std::string> extra) {
    auto args = std::vector<std::string>{"train-laser"};
    args.insert(args.end(), sim.begin(), sim.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  const auto all = with({"--out", (dir.path() / "all.txt").string()});
  REQUIRE(all.exit_code == 0);
  const auto held = with({"--hold-out-block", "1", "--out", (dir.path() / "block-1.txt").string()});
  INFO(held.err);
  REQUIRE(held.exit_code == 0);
  // About a quarter of every recording is left out.
  const long every = real_clusters(all.err);
  const long without = real_clusters(held.err);
  REQUIRE(every > 10000);
  CHECK(without < every * 85 / 100);
  CHECK(without > every * 60 / 100);
  CHECK_THAT(read_all(dir.path() / "block-1.txt"), Catch::Contains("--hold-out-block 1 --real-blocks 4"));

  SECTION("a block that is not there, or with the nested folds, is refused") {
    const auto beyond = with({"--hold-out-block", "4", "--out", (dir.path() / "x.txt").string()});
    CHECK(beyond.exit_code == 2);
    CHECK_THAT(beyond.err, Catch::Contains("--hold-out-block K needs"));
    const auto nested =
        with({"--hold-out-block", "0", "--real-folds", "4", "--out", (dir.path() / "x.txt").string()});
    CHECK(nested.exit_code == 2);
    CHECK(!fs::exists(dir.path() / "x.txt"));
  }

  SECTION("eval --held-out prints the side by side") {
    for (const std::string k : {"0", "2", "3"})
      fs::copy_file(dir.path() / "all.txt", dir.path() / ("block-" + k + ".txt"));
    const auto out = dir.path() / "eval";
    const auto eval = run_cli({"eval", "--out", out.string(), "--real-dir", real.string(), "--model",
                               (dir.path() / "all.txt").string(), "--skip-table2", "--skip-fusion",
                               "--skip-tracking", "--held-out", "tiny=" + dir.path().string(),
                               "--held-out-scenarios", "gym_static", "--held-out-sim-scans", "10"});
    INFO(eval.err);
    REQUIRE(eval.exit_code == 0);
    const auto md = read_all(out / "evaluation.md");
    CHECK_THAT(md, Catch::Contains("Classifiers side by side") && Catch::Contains("| tiny | boosted |"));
    CHECK(fs::exists(out / "det_held_out.png"));
    CHECK(fs::exists(out / "held_out_side_by_side.csv"));
    CHECK(fs::exists(out / "held_out_simulated.csv"));
  }

  SECTION("eval --held-out names what is wrong with its argument or directory") {
    const auto out = dir.path() / "eval";
    // The tests run in the build tree: the laser model of eval's other parts is named.
    const std::string model = (dir.path() / "all.txt").string();
    const auto no_name =
        run_cli({"eval", "--out", out.string(), "--real-dir", real.string(), "--model", model,
                 "--skip-table2", "--skip-fusion", "--skip-tracking", "--held-out", dir.path().string()});
    CHECK(no_name.exit_code == 2);
    CHECK_THAT(no_name.err, Catch::Contains("is not NAME=DIR"));
    const auto incomplete = run_cli({"eval", "--out", out.string(), "--real-dir", real.string(), "--model",
                                     model, "--skip-table2", "--skip-fusion", "--skip-tracking", "--held-out",
                                     "tiny=" + dir.path().string()});
    CHECK(incomplete.exit_code == 2);
    CHECK_THAT(incomplete.err, Catch::Contains("no block-0.*"));
  }
}
