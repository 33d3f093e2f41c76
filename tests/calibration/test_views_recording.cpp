// A view whose laser points come from a recording: the simulated UTM-30LX-EW serves a scan of the
// board, the live driver records it, and the views file selects the board readings of a range of
// its scans.
#include <catch2/catch.hpp>
#include <fstream>
#include <thread>

#include "support/scan_collector.hpp"
#include "support/temp_dir.hpp"
#include "synthetic_views.hpp"
#include "ugvwatch/calibration/views_file.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/replay/laser_recorder.hpp"
#include "ugvwatch/replay/recording_writer.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// Every scan the same: the board readings, a wall elsewhere.
class FixedScanSource final : public sim::ScanSource {
 public:
  explicit FixedScanSource(std::vector<std::uint32_t> ranges) : ranges_(std::move(ranges)) {}
  bool fill(std::uint64_t, std::span<std::uint32_t> ranges, std::span<std::uint32_t> intensities) override {
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      ranges[i] = ranges_.at(i);
      intensities[i] = 1000;
    }
    return true;
  }

 private:
  std::vector<std::uint32_t> ranges_;
};

void record(const fs::path& dir, const std::vector<std::uint32_t>& ranges, std::size_t count) {
  sim::SimulatedSensor sensor(sim::SimulatedSensorOptions{}, std::make_unique<FixedScanSource>(ranges));
  sensor.start();
  replay::Manifest manifest;
  manifest.node = "calibration-test";
  auto writer = replay::RecordingWriter::create(dir, manifest, replay::RecordingOptions{true, false});
  INFO((writer.ok() ? std::string() : writer.error().message));
  REQUIRE(writer.ok());
  ugvwatch::testing::ScanCollector live;
  {
    replay::LaserRecorder recorder(writer.value());
    hokuyo::HokuyoDriverOptions options;
    options.host = "127.0.0.1";
    options.port = sensor.port();
    hokuyo::HokuyoDriver driver(
        options, [&](const Scan& s) { live.add(s); }, {}, &recorder);
    driver.start();
    REQUIRE(live.wait_for(count, 10s));
    driver.stop();
    recorder.stop();
  }
  REQUIRE(writer->close().ok());
  sensor.stop();
}

}  // namespace

TEST_CASE("a view takes the board readings of a recording's scans", "[calibration][socket]") {
  const auto scene = calibration::testing::extrinsic_scene();
  std::mt19937_64 rng(3);
  const auto hits =
      calibration::testing::laser_hits_on_panel(scene.laser_to_camera, scene.board, scene.poses[0], 0.0, rng);
  REQUIRE(hits.size() >= 20);
  const auto ranges = calibration::testing::scan_with_board(hits, 6.0);
  ugvwatch::testing::TempDir dir;
  record(dir.path() / "rec", ranges, 8);

  std::ofstream(dir.path() / "views.json") << R"({"views": [
    {"plane": {"normal": [0, 0, 1], "distance": 2}, "recording": "rec", "scans": [2, 5],
     "select": {"bearing_deg": [-60, 60], "range_m": [0.3, 5.0]}},
    {"plane": {"normal": [0, 0, 1], "distance": 2}, "recording": "rec", "scans": 100,
     "select": {"bearing_deg": [-60, 60]}}]})";
  const auto file = calibration::read_views_file(dir.path() / "views.json");
  calibration::ViewsFile one = file;
  one.views.resize(1);
  const auto views = calibration::resolve_views(one, calibration::Intrinsics{});
  REQUIRE(views.size() == 1);
  const auto& points = views[0].view.laser_points;
  // Scans 2, 3, 4 and 5, each with exactly the board readings (the wall lies outside the range window).
  REQUIRE(points.size() == 4 * hits.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& hit = hits[i % hits.size()];
    const Eigen::Vector2d expected =
        calibration::testing::laser_point({hit.step, static_cast<double>(ranges[hit.step]) / 1000.0});
    CHECK((points[i] - expected).norm() < 1e-9);
  }

  CHECK_THROWS_WITH(calibration::resolve_views(file, calibration::Intrinsics{}),
                    Catch::Contains("view 2") && Catch::Contains("scans 100..100 were asked for"));
}
