#include <zlib.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "support/real_laser_dir.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/labels.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"

using ugvwatch::testing::TempDir;

namespace ev = ugvwatch::evaluation;
using Approx = Catch::Detail::Approx;

namespace {

void write_gz(const std::filesystem::path& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(gzwrite(f, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size()));
  REQUIRE(gzclose(f) == Z_OK);
}

}  // namespace

TEST_CASE("real scans: a crafted gzip file imports with invalid readings marked", "[evaluation][real]") {
  const TempDir dir;
  const auto path = dir.path() / "crafted.jsonl.gz";
  write_gz(path,
           R"({"t": 12.5, "angle_min": -1.0, "angle_increment": 0.01, "range_min": 0.03, "range_max": 11.0, )"
           R"("ranges": [1.5, null, 0.0, 0.02, 11.5, 2.0004, 11.0]})"
           "\n"
           "{\"t\": 13.0, \"angle_min\": -1.0, \"angle_increment\": 0.01, \"ranges\": [1.0]}\n"
           "\n"
           "not json at all\n"
           R"({"t": 13.5, "angle_min": -1.0, "angle_increment": 0.01, "range_min": 0.03, "range_max": 11.0, )"
           R"("ranges": [3.25], "legs": [[1.0, -0.5]]})");  // the last line has no newline
  const ev::RealScanFile file = ev::read_real_scans(path);
  REQUIRE(file.scans.size() == 2);
  REQUIRE(file.errors.size() == 2);
  CHECK_THAT(file.errors[0], Catch::Contains("crafted.jsonl.gz:2:") && Catch::Contains("\"range_min\""));
  CHECK_THAT(file.errors[1], Catch::Contains("crafted.jsonl.gz:4:") && Catch::Contains("not valid JSON"));

  const ev::RealScan& a = file.scans[0];
  CHECK(a.line == 1);
  CHECK(a.t_s == 12.5);
  CHECK(a.scan.seq == 0);
  CHECK(a.scan.host_ns == 12'500'000'000);
  CHECK(a.scan.geometry.first_step == 0);
  CHECK(a.scan.geometry.angle_of_step0_rad == -1.0);
  CHECK(a.scan.geometry.angle_increment_rad == 0.01);
  CHECK(a.scan.geometry.min_range_mm == 30);
  CHECK(a.scan.geometry.max_range_mm == 11000);
  CHECK(a.scan.geometry.bearing_rad(2) == Approx(-0.98));
  REQUIRE(a.scan.ranges_mm.size() == 7);
  CHECK(a.scan.ranges_mm[0] == 1500);
  CHECK(a.scan.ranges_mm[5] == 2000);
  CHECK(a.scan.ranges_mm[6] == 11000);
  CHECK(a.scan.valid_reading(0));
  CHECK(a.scan.valid_reading(6));
  for (std::size_t i : {1u, 2u, 3u, 4u}) {
    INFO("reading " << i);
    CHECK(a.scan.ranges_mm[i] == ev::kInvalidRangeCode);
    CHECK_FALSE(a.scan.valid_reading(i));
  }
  CHECK_FALSE(a.legs.has_value());

  const ev::RealScan& b = file.scans[1];
  CHECK(b.line == 5);
  CHECK(b.scan.seq == 1);
  REQUIRE(b.legs.has_value());
  REQUIRE(b.legs->size() == 1);
  CHECK(b.legs->front() == ugvwatch::laser::Point2{1.0, -0.5});
}

TEST_CASE("real scans: each malformed field is named", "[evaluation][real]") {
  const std::string ok_head = R"("t": 1, "angle_min": 0, "range_min": 0.1, "range_max": 5)";
  const auto error_of = [](const std::string& line) {
    try {
      (void)ev::parse_real_scan(line, 0);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of("{" + ok_head + R"(, "angle_increment": 0, "ranges": [1]})"),
             Catch::Contains("angle_increment"));
  CHECK_THAT(error_of("{" + ok_head + R"(, "angle_increment": 0.1})"), Catch::Contains("missing \"ranges\""));
  CHECK_THAT(error_of("{" + ok_head + R"(, "angle_increment": 0.1, "ranges": []})"),
             Catch::Contains("non-empty"));
  CHECK_THAT(error_of("{" + ok_head + R"(, "angle_increment": 0.1, "ranges": [1, "x"]})"),
             Catch::Contains("\"ranges\"[1]"));
  CHECK_THAT(error_of("{" + ok_head + R"(, "angle_increment": 0.1, "ranges": [1], "legs": [[1]]})"),
             Catch::Contains("\"legs\"[0]"));
  CHECK_THAT(error_of("[1, 2]"), Catch::Contains("JSON object"));
  CHECK_THROWS_WITH(ev::read_real_scans("/nonexistent-dir/x.jsonl.gz"), Catch::Contains("cannot open"));
}

TEST_CASE("labels: a label line round-trips and labels clusters", "[evaluation][labels]") {
  ev::ScanLabels l;
  l.seq = 4;
  l.humans = {{2.0, 0.0}};
  l.human_beams = {{10, 12}};
  l.region = ev::people_only_arc();
  const ev::ScanLabels back = ev::parse_scan_labels(ev::to_json_line(l));
  CHECK(back.seq == l.seq);
  CHECK(back.humans == l.humans);
  CHECK(back.human_beams == l.human_beams);
  REQUIRE(back.region.has_value());
  CHECK(back.region->max_bearing_rad == Approx(15.0 * std::numbers::pi / 180.0));

  using ugvwatch::laser::make_cluster;
  const auto near_leg = make_cluster({1, 2, 3}, {{2.1, 0.05}, {2.12, 0.0}, {2.1, -0.05}});
  const auto by_beams = make_cluster({10, 11, 20}, {{3.0, 0.0}, {3.0, 0.02}, {3.0, 0.04}});
  const auto in_arc = make_cluster({30, 31, 32}, {{4.0, 0.5}, {4.0, 0.52}, {4.0, 0.54}});
  const auto outside = make_cluster({40, 41, 42}, {{0.0, 3.0}, {0.0, 3.02}, {0.0, 3.04}});
  CHECK(ev::label_cluster(near_leg, back) == ev::ClusterLabel::human);
  CHECK(ev::label_cluster(by_beams, back) == ev::ClusterLabel::human);
  CHECK(ev::label_cluster(in_arc, back) == ev::ClusterLabel::not_human);
  CHECK(ev::label_cluster(outside, back) == ev::ClusterLabel::unknown);
  CHECK_THROWS_WITH(ev::parse_scan_labels(R"({"humans": []})"), Catch::Contains("\"seq\" or \"t\""));
  CHECK_THROWS_WITH(ev::parse_scan_labels(R"({"seq": 1, "human_beams": [[5, 2]]})"),
                    Catch::Contains("first beam after last"));
}

TEST_CASE("real scans: the development recordings import with the counts their README states",
          "[evaluation][real][data]") {
  const std::filesystem::path dir =
      ugvwatch::testing::real_laser_test_dir().value_or(std::filesystem::path{});
  if (dir.empty()) {
    WARN("real laser recordings not found: set UGVWATCH_REAL_LASER_DIR; test skipped");
    return;
  }
  const struct {
    const char* file;
    std::size_t scans;
    std::size_t legs;  // 0: a raw file without legs
  } expected[] = {{"positive_1.jsonl.gz", 400, 0},
                  {"positive_1_extracted.jsonl.gz", 197, 324},
                  {"positive_6.jsonl.gz", 355, 0},
                  {"positive_6_extracted.jsonl.gz", 187, 303},
                  {"negative_2_left_scan.jsonl.gz", 435, 0}};
  for (const auto& e : expected) {
    INFO(e.file);
    const ev::RealScanFile f = ev::read_real_scans(dir / e.file);
    CHECK(f.errors.empty());
    CHECK(f.scans.size() == e.scans);
    std::size_t legs = 0;
    for (const auto& s : f.scans) {
      CHECK(s.scan.ranges_mm.size() == 768);
      CHECK(s.scan.geometry.angle_increment_rad == Approx(2 * std::numbers::pi / 1024));
      CHECK(s.scan.geometry.max_range_mm == 11000);
      if (s.legs) legs += s.legs->size();
    }
    CHECK(legs == e.legs);
  }
}
