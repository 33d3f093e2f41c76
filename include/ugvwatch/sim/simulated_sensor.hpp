// A simulated Hokuyo on TCP, or on a pseudo-terminal as a USB scanner (CDC-ACM) is seen by its
// host: the same commands and replies as the sensor, paced from its own clock
// (40 Hz for the UTM-30LX-EW it presents by default; any PP geometry and motor speed can be
// presented, see sensor_profile.hpp), a device clock with offset and drift, and injectable faults.
// Scans come from a ScanSource (a scene, a recording, or a test pattern).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "ugvwatch/sim/sensor_profile.hpp"

namespace ugvwatch::sim {

// Fills the ranges (mm, SCIP codes kept) and intensities of the full scan (index = step, steps
// 0..AMAX of the presented sensor; 0..1080 for the UTM-30LX-EW) whose
// scan starts at `scan_index` (0, 1, 2, ... counting from the simulated sensor's boot).
// Returns false when the source is exhausted (a recording that ended): the sensor then stalls.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual bool fill(std::uint64_t scan_index, std::span<std::uint32_t> ranges_mm,
                    std::span<std::uint32_t> intensities) = 0;
};

struct SensorFaults {
  std::uint64_t bad_checksum_every = 0;  // corrupt one data line of every Nth scan (0: never)
  std::uint64_t garbage_every = 0;       // insert random bytes before every Nth scan reply
  bool split_writes = false;             // write replies in small random pieces with pauses
  std::uint64_t disconnect_after = 0;    // close the connection after N scans on it (0: never);
                                         // on a pty: unplug, and replug after replug_ms
  std::int64_t replug_ms = 1000;         // pty: an unplugged device is back (a new pty) after this
  std::uint64_t stall_after = 0;         // after N scans on a connection, stop sending for stall_ms
  std::int64_t stall_ms = 0;
  std::uint64_t reboot_after = 0;        // after N scans: drop the client, reset the clock, boot for boot_ms
  std::int64_t boot_ms = 300;
  std::uint64_t truncate_every = 0;      // cut every Nth scan reply short (a lost segment)
  bool refuse_time_sync = false;         // answer TM with an error status, as a sensor that has none
};

struct SensorClockModel {
  std::uint32_t initial_ms = 0;  // device counter at boot (e.g. 2^24 - 2000 to test the wrap)
  double drift_ppm = 0.0;        // device clock runs (1 + drift) times as fast as the host's
};

struct SimulatedSensorOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 0;  // 0: any free port; see SimulatedSensor::port()
  // Non-empty: no TCP; serve on a pseudo-terminal (raw) behind a symlink at this path, as a
  // stable /dev/serial/by-id name. Unplugging (drop_client(), disconnect_after, reboot_after)
  // closes the pty and removes the link; replug_ms later the link points at a new pty, of
  // another number.
  std::string pty_link;
  // false: a model without intensities (URG-04LX-UG01): ME and GE are unknown commands ("0E").
  bool has_intensities = true;
  hokuyo::SensorParameters sensor = utm30lx_ew_parameters();  // what PP reports, and the pacing
  SensorClockModel clock;
  SensorFaults faults;
  std::uint64_t seed = 1;
};

struct SimulatedSensorCounters {
  std::uint64_t connections = 0;
  std::uint64_t scans_sent = 0;
  std::uint64_t corrupted_scans = 0;
  std::uint64_t commands = 0;
  std::uint64_t reboots = 0;
};

class SimulatedSensor {
 public:
  SimulatedSensor(SimulatedSensorOptions options, std::unique_ptr<ScanSource> source);
  ~SimulatedSensor();
  SimulatedSensor(const SimulatedSensor&) = delete;
  SimulatedSensor& operator=(const SimulatedSensor&) = delete;

  // Binds (or opens the pty and makes the link) and starts serving on its own thread; throws
  // std::runtime_error if it cannot.
  void start();
  void stop();

  [[nodiscard]] std::uint16_t port() const;
  [[nodiscard]] SimulatedSensorCounters counters() const;
  // Drops the current client at once, as a cable pulled out (on a pty: unplugs the device).
  void drop_client();
  // The pty the link points at now ("" while unplugged, or on TCP).
  [[nodiscard]] std::string pty_name() const;

  // The device time (raw 24-bit ms) that scan `index` carries; for tests.
  [[nodiscard]] std::uint32_t device_ms_of_scan(std::uint64_t index) const;

  [[nodiscard]] std::int64_t scan_period_ns() const;

  // CLOCK_REALTIME at which scan `index` started (since the last boot), as the sensor itself
  // saw it: what a driver's host_ns for that scan should be; for tests.
  [[nodiscard]] std::int64_t scan_start_realtime_ns(std::uint64_t index) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ugvwatch::sim
