// One line of text per message for a person at a terminal (`ugvwatch listen`), e.g.
//   ugv1 #1234 detection 12:00:01.123 ALARM 2 humans: id7 (6.40,1.92) 6.7m 16.7° p=0.87 cam, ...
//   ugv1 #1235 heartbeat laser ok camera ok 40.0 scans/s 60.0 frames/s 40.0 cycles/s dropped 0 scans 3 frames
//   p99 6.20 ms
// Times are the scan's stamp in local time. The node name is shown through escape_bytes(): what a
// terminal would act on, as \xNN.
#pragma once

#include <string>

#include "ugvwatch/output/alarm_types.hpp"

namespace ugvwatch::output {

[[nodiscard]] std::string message_line(const AlarmMessage& message);

// "HH:MM:SS.mmm" of a CLOCK_REALTIME time in ns, in local time.
[[nodiscard]] std::string local_clock_text(std::int64_t realtime_ns);

}  // namespace ugvwatch::output
