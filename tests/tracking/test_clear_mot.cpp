#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "ugvwatch/tracking/clear_mot.hpp"

using namespace ugvwatch::tracking;

using Frame = std::vector<LabelledPosition>;

TEST_CASE("CLEAR-MOT: exact tracking offset by 0.1 m scores MOTA 1 and MOTP 0.1", "[tracking][clear_mot]") {
  ClearMot mot;
  for (int f = 0; f < 3; ++f) {
    const double x = 0.5 * f;
    mot.add_frame(Frame{{1, x, 0.0}, {2, x, 3.0}}, Frame{{10, x + 0.1, 0.0}, {20, x, 3.1}});
  }
  const ClearMotCounts& c = mot.counts();
  CHECK(c.frames == 3);
  CHECK(c.ground_truth == 6);
  CHECK(c.hypotheses == 6);
  CHECK(c.matches == 6);
  CHECK(c.misses == 0);
  CHECK(c.false_positives == 0);
  CHECK(c.id_switches == 0);
  CHECK(c.mota() == 1.0);
  CHECK(c.motp_m() == Approx(0.1));
}

TEST_CASE("CLEAR-MOT: a new hypothesis id on the same object is one id switch", "[tracking][clear_mot]") {
  ClearMot mot;
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{{1, 0.1, 0.0}});
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{{2, 0.1, 0.0}});  // the tracker lost it and began anew
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{{2, 0.1, 0.0}});
  const ClearMotCounts& c = mot.counts();
  CHECK(c.matches == 3);
  CHECK(c.id_switches == 1);
  CHECK(c.mota() == Approx(1.0 - 1.0 / 3.0));
}

TEST_CASE("CLEAR-MOT: misses and false positives, including a pair beyond the threshold",
          "[tracking][clear_mot]") {
  ClearMot mot;  // 0.5 m
  // Frame 1: object 2 has no hypothesis (a miss); hypothesis 9 has no object (a false positive).
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 5.0, 0.0}}, Frame{{1, 0.2, 0.0}, {9, 10.0, 0.0}});
  // Frame 2: hypothesis 2 is 0.6 m from object 2: a miss and a false positive, not a match.
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 5.0, 0.0}}, Frame{{1, 0.0, 0.3}, {2, 5.0, 0.6}});
  const ClearMotCounts& c = mot.counts();
  CHECK(c.ground_truth == 4);
  CHECK(c.matches == 2);
  CHECK(c.misses == 2);
  CHECK(c.false_positives == 2);
  CHECK(c.id_switches == 0);
  CHECK(c.mota() == Approx(0.0).margin(1e-12));
  CHECK(c.motp_m() == Approx((0.2 + 0.3) / 2.0));
}

TEST_CASE("CLEAR-MOT: a correspondence is kept while within the threshold, even if another is nearer",
          "[tracking][clear_mot]") {
  ClearMot mot;
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{{1, 0.3, 0.0}});
  // Hypothesis 2 is nearer, but 1 is still within 0.5 m: kept, and 2 is a false positive.
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{{1, 0.45, 0.0}, {2, 0.05, 0.0}});
  CHECK(mot.counts().id_switches == 0);
  CHECK(mot.counts().false_positives == 1);
  CHECK(mot.counts().total_distance_m == Approx(0.3 + 0.45));
  // Now hypothesis 1 is beyond the threshold: the object goes to 2, a switch.
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{{1, 0.7, 0.0}, {2, 0.05, 0.0}});
  const ClearMotCounts& c = mot.counts();
  CHECK(c.matches == 3);
  CHECK(c.id_switches == 1);
  CHECK(c.false_positives == 2);
  CHECK(c.motp_m() == Approx((0.3 + 0.45 + 0.05) / 3.0));
}

TEST_CASE("CLEAR-MOT: the rest are matched for the most pairs, not greedily", "[tracking][clear_mot]") {
  ClearMot mot;
  // Nearest first would pair object 1 with hypothesis 1 (0.3 m) and leave object 2 unmatched
  // (1.0 m from hypothesis 2); the optimal matching pairs both.
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 0.6, 0.0}}, Frame{{1, 0.3, 0.0}, {2, -0.4, 0.0}});
  const ClearMotCounts& c = mot.counts();
  CHECK(c.matches == 2);
  CHECK(c.misses == 0);
  CHECK(c.false_positives == 0);
  CHECK(c.total_distance_m == Approx(0.4 + 0.3));
}

TEST_CASE("CLEAR-MOT: two objects exchanging hypotheses are two id switches", "[tracking][clear_mot]") {
  ClearMot mot;
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 2.0, 0.0}}, Frame{{7, 0.0, 0.1}, {8, 2.0, 0.1}});
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 2.0, 0.0}}, Frame{{8, 0.0, 0.1}, {7, 2.0, 0.1}});
  CHECK(mot.counts().id_switches == 2);
  CHECK(mot.counts().mota() == Approx(1.0 - 2.0 / 4.0));
}

TEST_CASE("CLEAR-MOT: a fragmentation is a track resumed after misses, not after absence",
          "[tracking][clear_mot]") {
  ClearMot mot;
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 3.0, 0.0}}, Frame{{1, 0.0, 0.0}, {2, 3.0, 0.0}});
  // Object 1 present but not tracked; object 2 out of sight (not ground truth this frame).
  mot.add_frame(Frame{{1, 0.0, 0.0}}, Frame{});
  mot.add_frame(Frame{{1, 0.0, 0.0}, {2, 3.0, 0.0}}, Frame{{1, 0.0, 0.0}, {2, 3.0, 0.0}});
  const ClearMotCounts& c = mot.counts();
  CHECK(c.misses == 1);
  CHECK(c.fragmentations == 1);
  CHECK(c.id_switches == 0);
  CHECK(c.ground_truth == 5);
}

TEST_CASE("CLEAR-MOT: no ground truth and no matches give NaN, not a number made up",
          "[tracking][clear_mot]") {
  ClearMot mot;
  mot.add_frame(Frame{}, Frame{{1, 0.0, 0.0}});
  CHECK(std::isnan(mot.counts().mota()));
  CHECK(std::isnan(mot.counts().motp_m()));
  CHECK(mot.counts().false_positives == 1);
}

TEST_CASE("CLEAR-MOT: bad frames and thresholds are errors naming the problem", "[tracking][clear_mot]") {
  CHECK_THROWS_WITH(ClearMot(0.0), Catch::Contains("threshold"));
  CHECK_THROWS_WITH(ClearMot(std::nan("")), Catch::Contains("threshold"));
  ClearMot mot;
  CHECK_THROWS_WITH(mot.add_frame(Frame{{3, 0.0, 0.0}, {3, 1.0, 0.0}}, Frame{}),
                    Catch::Contains("object id 3 appears twice"));
  CHECK_THROWS_WITH(mot.add_frame(Frame{}, Frame{{4, std::nan(""), 0.0}}),
                    Catch::Contains("hypothesis 4 has a non-finite position"));
  CHECK(mot.counts().frames == 0);
}
