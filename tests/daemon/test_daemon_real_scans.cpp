// Real scans through the whole daemon: a real recording (docs/evaluation.md, "Real scans") written
// as the recording of the sensor that measured it, replayed by the daemon; every scan gives one
// detection datagram whose humans are exactly the clusters the laser detector, run on the scan by
// itself, finds at laser_model.threshold, and those its hysteresis keeps. This ties the daemon's datagrams to the scan-level measure
// the evaluation reports.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include "daemon_rig.hpp"
#include "support/real_laser_dir.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/laser/classifier.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"
#include "ugvwatch/sim/scan_list_source.hpp"
#include "ugvwatch/sim/sensor_profile.hpp"
#include "ugvwatch/wiring/laser_options.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST_CASE("daemon: real scans replayed report per scan what the laser detector finds",
          "[daemon][replay][real]") {
  // The boosted model by its path, and the shipped cutout networks by their bare file names, which
  // the daemon finds among the installed models (the build tree's share/ugvwatch here).
  const std::string model_setting =
      GENERATE(as<std::string>{}, testing::shipped_laser_model(), "laser-cnn-cluster.cnn", "laser-cnn-point.cnn",
               "laser-ensemble.txt");
  INFO(model_setting);
  const auto model_file = model_setting.find('/') == std::string::npos
                              ? (fs::path(UGVWATCH_SOURCE_DIR) / "models" / model_setting).string()
                              : model_setting;
  const auto dir = testing::real_laser_test_dir();
  if (!dir) {
    WARN("real laser recordings not found: set UGVWATCH_REAL_LASER_DIR; test skipped");
    return;
  }
  auto file = evaluation::read_real_scans(*dir / "positive_1_extracted.jsonl.gz");
  REQUIRE(file.scans.size() > 60);
  file.scans.resize(60);
  std::vector<Scan> scans;
  for (const auto& s : file.scans) scans.push_back(s.scan);
  const auto sensor =
      sim::parameters_for_scans(scans[0].geometry, scans[0].ranges_mm.size(), 7.5, "real-scans");
  REQUIRE(sensor);
  CHECK(sensor->angular_resolution == 1024);
  CHECK(sensor->first_step == 128);
  CHECK(sensor->last_step == 895);
  CHECK(sensor->rpm == 450);

  const testing::TempDir tmp;

  const auto recording = tmp / "recording";
  sim::SynthesisOptions synthesis;
  synthesis.sensor = *sensor;
  synthesis.source = std::make_shared<sim::ScanListSource>(scans, sensor->first_step, false);
  synthesis.seconds = 3600;
  const auto written = sim::synthesize_recording(recording, synthesis);
  REQUIRE(written);
  CHECK(written.value().scans == scans.size());

  testing::UdpCollector alarms;
  daemon::DaemonOptions options;
  options.replay_directory = recording.string();
  options.replay_speed = 0;
  // The shipped model at the shipped threshold: what a user's daemon runs on such scans.
  const auto config = testing::daemon_config(
      1, alarms.port(),
      {"alarm.send_empty=true", "laser_model.path=\"" + model_setting + "\"",
       "laser_model.threshold=" + std::to_string(config::LaserModelSettings{}.threshold)});
  testing::DaemonThread daemon(options, config);
  daemon.start();
  std::vector<output::DetectionMessage> detections;
  for (int i = 0; i < 60 && detections.size() < scans.size(); ++i) {
    for (const auto& m : alarms.collect(100ms))
      if (const auto* d = std::get_if<output::DetectionMessage>(&m)) detections.push_back(*d);
  }
  CHECK(daemon.join() == 0);
  REQUIRE(detections.size() == scans.size());

  laser::LaserDetector detector(laser::load_classifier(model_file),
                                wiring::segmentation_params(config.segmentation));
  // The decision written out: P_laser at the threshold, or at keep_threshold near a human of the
  // scans of the last keep_seconds (docs/laser.md, "Keeping a person"), by the datagrams' stamps.
  const auto& m = config.laser_model;
  std::vector<std::pair<std::int64_t, std::vector<laser::Point2>>> history;
  std::size_t humans = 0, kept = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    INFO("scan " << k);
    const auto stamp = detections[k].stamp_ns;
    const auto near_recent = [&](laser::Point2 p) {
      for (const auto& [t, past] : history) {
        if (stamp - t > static_cast<std::int64_t>(m.keep_seconds * 1e9)) continue;
        for (const auto& q : past)
          if (laser::distance(p, q) <= m.keep_radius) return true;
      }
      return false;
    };
    std::vector<laser::Point2> expected;
    for (const auto& d : detector.detect(scans[k])) {
      if (d.probability >= m.threshold) {
        expected.push_back(d.cluster.centroid);
      } else if (d.probability >= m.keep_threshold && near_recent(d.cluster.centroid)) {
        expected.push_back(d.cluster.centroid);
        ++kept;
      }
    }
    history.emplace_back(stamp, expected);
    // The datagram lists humans nearest first; compare as sets.
    std::vector<laser::Point2> reported;
    for (const auto& h : detections[k].humans) reported.push_back({h.x, h.y});
    const auto by_x = [](laser::Point2 a, laser::Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
    std::sort(reported.begin(), reported.end(), by_x);
    std::sort(expected.begin(), expected.end(), by_x);
    REQUIRE(reported.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      // Datagrams carry positions to the centimetre.
      CHECK(reported[i].x == Approx(expected[i].x).margin(0.006));
      CHECK(reported[i].y == Approx(expected[i].y).margin(0.006));
    }
    humans += expected.size();
  }
  CHECK(humans > 0);
  if (model_setting == testing::shipped_laser_model()) CHECK(kept > 0);  // the shipped hysteresis did keep some
}
