// Temporal confirmation of the alarm: a human raises it only when humans were reported near the
// same place in enough of the last scans (docs/alarms.md, "Confirmed alarms"). A leg-shaped chair
// leg that the laser flags in one scan and not the next raises no alarm; a person who stays in
// view does, a few scans late. The humans of the datagrams are not filtered by it.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ugvwatch/pipeline/seen_human.hpp"

namespace ugvwatch::pipeline {

struct AlarmConfirmationOptions {
  int hits = 1;           // scans, this one included, that must hold a human near the same place
  int scans = 1;          // out of this many last scans; hits = scans = 1: every human alarms at once
  double radius_m = 0.5;  // "near": within this distance of the human of this scan
  friend bool operator==(const AlarmConfirmationOptions&, const AlarmConfirmationOptions&) = default;
};

class AlarmConfirmation {
 public:
  // Throws std::invalid_argument unless 1 <= hits <= scans and radius_m > 0.
  explicit AlarmConfirmation(AlarmConfirmationOptions options = {});

  // This scan's humans; true when one inside the zone had a human (inside the zone or not: a
  // person walking in was seen before) within radius_m in at least `hits` of the last `scans`
  // scans, this one counted. Allocates only when a scan holds more humans than any before it.
  bool update(std::span<const SeenHuman> humans);

  // Makes room for scans of up to `humans` humans, so that update() does not allocate for them.
  void reserve(std::size_t humans);

  // Forgets the scans seen so far (a replay that starts over, new options).
  void reset();

 private:
  [[nodiscard]] bool near_one_of(const SeenHuman& h, const std::vector<SeenHuman>& scan) const;

  AlarmConfirmationOptions options_;
  std::vector<std::vector<SeenHuman>> history_;  // ring of the last scans - 1 scans' humans
  std::size_t next_ = 0;                         // slot the next scan overwrites
  std::size_t filled_ = 0;                       // slots holding a scan
};

}  // namespace ugvwatch::pipeline
