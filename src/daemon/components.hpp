// The running parts of ugvwatchd and how each is built from a configuration. Each part is built by
// a function of its own, so that a reload (SIGHUP) can build exactly the parts whose settings
// changed, and only then replace them (docs/configuration.md, "Reload").
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "alarm_sink.hpp"
#include "odometry_input.hpp"
#include "ugvwatch/camera/camera.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/common/result.hpp"
#include "ugvwatch/config/config.hpp"
#include "ugvwatch/daemon/daemon.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/mqtt/mqtt_output.hpp"
#include "ugvwatch/output/alarm_publisher.hpp"
#include "ugvwatch/output/udp_sender.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/replay/camera_recorder.hpp"
#include "ugvwatch/replay/laser_recorder.hpp"
#include "ugvwatch/replay/recording_writer.hpp"
#include "ugvwatch/view/debug_stream.hpp"

namespace ugvwatch::daemon {

// The frame size rule at the door of the pipeline (docs/cameras.md): judges each new frame size
// once, on the one thread that produces frames.
struct FrameSizeGate {
  cv::Size calibration;
  cv::Size last{0, 0};
  bool accepted = true;
};

// The detection stages a configuration asks for, with the model file they were read from.
struct DetectionStages {
  std::unique_ptr<laser::LaserDetector> laser;
  std::unique_ptr<pipeline::CameraStage> camera;  // null: no vision stage
  std::optional<FrameSizeGate> frame_gate;        // set with a vision stage
  std::string model_path;
  std::string model_kind;  // laser::classifier_kind: boosted, cnn-cluster, cnn-point
  std::string model_crc32;
};

// `camera_frames`: whether frames will come (a camera is configured, or the replay has them).
[[nodiscard]] Result<DetectionStages> make_detection_stages(const config::Config& config, bool camera_frames);

// Writes the configured recording: the writer and the recorders the drivers feed. The writer is
// held by pointer: the recorders keep a reference to it while the parts move.
struct RecordingParts {
  std::unique_ptr<replay::RecordingWriter> writer;
  std::unique_ptr<replay::LaserRecorder> laser;
  std::unique_ptr<replay::CameraRecorder> camera;
};
// Empty parts when record.directory is "".
[[nodiscard]] Result<RecordingParts> open_recording(const config::Config& config);

// Everything of one running daemon. Threads: the laser driver's and the camera's call
// offer_scan/offer_frame and the state setters; the pipeline thread runs the sink (and, on
// replay, fill_heartbeat); everything else is the main thread's.
struct Components {
  config::Config config;
  bool replay = false;
  bool replay_frames = false;  // the replayed recording has a camera stream

  std::unique_ptr<OdometryInput> odometry;  // before the sink, which reads it, so it is destroyed after
  // Odometry inputs a reload replaced, freed once the sink no longer reads them.
  std::vector<std::unique_ptr<OdometryInput>> replaced_odometry;
  // The publisher is shared by the sink (pipeline thread) and the heartbeat (main thread).
  std::mutex publisher_mutex;
  std::unique_ptr<output::AlarmPublisher> publisher;
  RepeatLimiter heartbeat_not_sent_log;  // docs/reliability.md, "Logs"
  // The fleet output (null: mqtt.url = ""), fed by the publisher; main thread only, swapped by a
  // reload under publisher_mutex.
  std::unique_ptr<mqtt::MqttOutput> mqtt;
  // The debug stream for `ugvwatch view` (null: view.stream = ""). Read by the sink's observer on
  // the pipeline thread, and replaced by a reload there, between two cycles; shared, so that the
  // replacement can travel in a copyable update.
  std::shared_ptr<view::DebugStream> debug_stream;
  std::unique_ptr<AlarmSink> sink;
  std::unique_ptr<pipeline::Pipeline> pipeline;

  RecordingParts recording;
  std::unique_ptr<hokuyo::HokuyoDriver> laser;
  std::unique_ptr<camera::Camera> camera;

  std::thread replay_thread;
  std::thread camera_replay_thread;
  std::atomic<bool> replay_stop{false};
  std::atomic<bool> replay_done{false};

  std::atomic<SensorState> laser_state{SensorState::down};
  // Written by the laser driver's thread on a change, read for the heartbeat.
  std::mutex laser_reason_mutex;
  std::string laser_reason = "connecting";

  // The model file in use; a reload may change it while a replay's heartbeat reads it.
  std::mutex model_mutex;
  std::string laser_model_path;
  std::string laser_model_crc32;

  // The camera's state as the heartbeat tells it: the driver's own, unless its frames are of a
  // size the frame size rule refuses (docs/cameras.md), which makes it "down" with that reason.
  mutable std::mutex camera_mutex;
  SensorState camera_driver_state = SensorState::off;  // guarded by camera_mutex
  std::string camera_driver_reason;                    // guarded by camera_mutex
  std::string camera_refusal;                          // guarded by camera_mutex; "" = none
  std::uint64_t vision_errors_seen = 0;                // heartbeat side only

  // Unset without a vision stage: then the size of a frame matters to nothing. A reload may
  // replace it while frames come, hence its lock (uncontended: one frame thread).
  std::mutex gate_mutex;
  std::optional<FrameSizeGate> frame_gate;  // guarded by gate_mutex

  std::int64_t started_mono_ns = 0;
  std::int64_t next_heartbeat_mono_ns = 0;
  struct RateSample {
    std::int64_t time_ns = 0;
    std::uint64_t scans = 0;
    std::uint64_t frames = 0;
    std::uint64_t cycles = 0;
  } last_rates;
  output::HeartbeatMessage heartbeat;

  std::uint64_t watchdog_ticks_seen = 0;
  std::int64_t next_watchdog_mono_ns = 0;

  void set_camera_driver_state(SensorState state, std::string_view reason);
  void set_camera_refusal(std::string refusal);
  // Whether a frame may go to the pipeline; judges each new size once (docs/cameras.md).
  bool admit_frame(const Frame& frame);
  void set_frame_gate(std::optional<FrameSizeGate> gate);
  void set_laser_model(std::string path, std::string crc32);

  void fill_heartbeat(output::HeartbeatMessage& hb, std::int64_t now_ns, bool replay_time);

  // The live sensors, fed to the pipeline and to the recorders (not started).
  void make_laser_driver(const config::Config& settings);
  [[nodiscard]] Result<std::unique_ptr<camera::Camera>> make_camera(const config::Config& settings,
                                                                    const DaemonOptions& options);

  // The fleet output a configuration asks for (null when mqtt.url is ""), not started.
  [[nodiscard]] static output::Result<std::unique_ptr<mqtt::MqttOutput>> make_mqtt(const config::Config& settings);
  // The debug stream a configuration asks for (null when view.stream is "").
  [[nodiscard]] static output::Result<std::shared_ptr<view::DebugStream>> make_debug_stream(
      const config::Config& settings);
  // Stops the running fleet output (its "offline" published) and starts `next` in its place.
  void replace_mqtt(std::unique_ptr<mqtt::MqttOutput> next);

  // Producers first, so that nothing is offered to a stopped pipeline; the output last.
  void stop();
  // The drivers and what records them, in the order that keeps a recording whole: drivers first.
  void stop_sensors();

 private:
  void camera_heartbeat(output::HeartbeatMessage& hb, const pipeline::PipelineStats& s);
};

// The settings the pipeline judges clusters by (what a reload may change between two cycles).
[[nodiscard]] pipeline::DecisionSettings decision_settings(const config::Config& config);

// A reason as the heartbeat carries it: short enough that the datagram stays within its limit
// even with every byte escaped, cut on a UTF-8 character boundary.
[[nodiscard]] std::string heartbeat_reason(std::string_view reason);

}  // namespace ugvwatch::daemon
