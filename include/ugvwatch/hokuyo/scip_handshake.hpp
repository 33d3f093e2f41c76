// The command sequence that brings a freshly connected UTM-30LX-EW into streaming:
//   SCIP2.0 → QT → VV → PP → II → TM0 → TM1 ×N → TM2 → BM → MD/ME
// QT first stops whatever a previous client left running. The TM exchange anchors the device
// clock; a sensor that refuses it still streams (the clock then bootstraps from the scans).
// The steps streamed are resolved against PP: an unset end of the requested range is the sensor's
// own (AMIN, AMAX), and a range the sensor does not have ends the handshake with a reason naming
// PP's values, before the stream command could be refused with status 04.
// Pure logic: it says what to send next and judges each reply; the transport does the I/O.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/hokuyo/scip_commands.hpp"
#include "ugvwatch/hokuyo/scip_response.hpp"
#include "ugvwatch/hokuyo/sensor_info.hpp"

namespace ugvwatch::hokuyo {

class ScipHandshake {
 public:
  static constexpr int kTimeSyncSamples = 10;

  // `request`'s start and end steps are replaced by `steps` resolved against the PP reply.
  ScipHandshake(StreamRequest request, StepRange steps, std::string tag);

  // The first command to send.
  [[nodiscard]] std::string start();

  struct Step {
    std::optional<std::string> send;  // the next command, if any
    bool streaming = false;           // the stream command was acknowledged
    std::string failure;              // non-empty: give up on this connection (why)
    std::string warning;              // non-empty: a degraded but usable sensor (log it)
    // The failure is the request's (steps the sensor does not have): reconnecting cannot help
    // until the sensor or the configuration changes, so the driver retries at its slowest.
    bool configuration = false;
  };
  // Judges a reply; replies that are not to the pending command are ignored (empty Step).
  [[nodiscard]] Step on_reply(const ScipResponse& reply);

  [[nodiscard]] bool streaming() const { return stage_ == Stage::streaming; }
  [[nodiscard]] const std::string& pending_echo() const { return pending_; }
  [[nodiscard]] std::string stop_command() const;  // QT, tagged
  // The request as sent (its steps resolved once PP was answered).
  [[nodiscard]] const StreamRequest& request() const { return request_; }
  // PP's reply, once read.
  [[nodiscard]] const std::optional<SensorParameters>& parameters() const { return parameters_; }

 private:
  enum class Stage { scip2, quit, version, parameters, state, tm_enter, tm_sample, tm_leave, laser_on, stream, streaming };

  std::string issue(Stage stage);
  std::string command_for(Stage stage) const;

  // Fails, saying why, when the configured range does not fit the sensor.
  Status resolve_steps(const SensorParameters& sensor);

  StreamRequest request_;
  StepRange steps_;
  std::optional<SensorParameters> parameters_;
  std::string tag_;
  Stage stage_ = Stage::scip2;
  std::string pending_;  // echo expected for the pending command (no trailing LF)
  int samples_taken_ = 0;
};

}  // namespace ugvwatch::hokuyo
