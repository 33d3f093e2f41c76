// The live SCIP 2.0 driver: one TCP connection (UTM-30LX-EW) or one serial device (the USB
// Hokuyos: UTM-30LX, URG-04LX-UG01) over Boost.Asio, one I/O thread, no blocking call on it. It
// connects or opens, runs the handshake, streams, and on any fault (refused, reset, device
// unplugged, reply timeout, stalled stream, sensor reboot) closes, waits with exponential back-off
// and starts over. Decoding is the shared ScanStream whatever the transport, so a recording of its
// transport events replays identically (docs/design.md, "Serial transport").
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "ugvwatch/common/sensor_state.hpp"
#include "ugvwatch/hokuyo/scip_commands.hpp"
#include "ugvwatch/hokuyo/transport_events.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::hokuyo {

struct HokuyoDriverOptions {
  std::string host = "192.168.0.10";
  std::uint16_t port = 10940;
  // Non-empty: the serial device instead of TCP (host and port unused). Opened anew, and so
  // resolved anew, on every attempt: a /dev/serial/by-id link follows the scanner to a new node.
  std::string device;
  int baud = 115200;  // serial only; a USB (CDC-ACM) scanner ignores it
  StreamRequest request;  // its start/end steps come from `steps`, resolved against the sensor's PP
  StepRange steps;        // unset ends: the sensor's AMIN / AMAX
  std::chrono::milliseconds connect_timeout{2000};  // TCP only
  std::chrono::milliseconds reply_timeout{1000};   // per handshake command
  std::chrono::milliseconds stale_after{500};      // no scan for this long: state "stale"
  std::chrono::milliseconds stall_timeout{2000};   // no scan for this long: reconnect
  std::chrono::milliseconds backoff_min{100};
  std::chrono::milliseconds backoff_max{5000};
};

struct HokuyoDriverCounters {
  std::uint64_t scans = 0;
  std::uint64_t dropped_scans = 0;     // corrupt, truncated, unsolicited or error-status scans
  std::uint64_t dropped_replies = 0;   // other malformed replies
  std::uint64_t connections = 0;       // successful TCP connections or serial device opens
  std::uint64_t connect_failures = 0;  // refused, unreachable, absent, busy, timed out, handshake failed
  std::uint64_t stalls = 0;            // streams that stopped sending and were restarted
  std::uint64_t bytes_received = 0;
};

class HokuyoDriver {
 public:
  // Both run on the driver's I/O thread and must not block: hand the scan over and return.
  using ScanCallback = std::function<void(const Scan&)>;
  using StateCallback = std::function<void(SensorState state, std::string_view reason)>;

  // `tap`, if given, sees every transport event first (the recorder) and must outlive the driver.
  HokuyoDriver(HokuyoDriverOptions options, ScanCallback on_scan, StateCallback on_state,
               TransportEventSink* tap = nullptr);
  ~HokuyoDriver();
  HokuyoDriver(const HokuyoDriver&) = delete;
  HokuyoDriver& operator=(const HokuyoDriver&) = delete;

  void start();
  // Stops the stream (QT), closes the connection and joins the I/O thread, within about 300 ms.
  void stop();

  [[nodiscard]] HokuyoDriverCounters counters() const;
  [[nodiscard]] SensorState state() const { return state_.load(); }

  // Parses "tcp://host:port", "tcp://[v6]:port" or "host:port"; empty error string on success.
  static std::string parse_address(std::string_view address, std::string& host, std::uint16_t& port);
  // The same, or "serial:///dev/DEVICE" (into options.device); sets host/port or device only.
  static std::string parse_address(std::string_view address, HokuyoDriverOptions& options);

 private:
  class Session;
  std::unique_ptr<Session> session_;
  std::atomic<SensorState> state_{SensorState::down};
};

}  // namespace ugvwatch::hokuyo
