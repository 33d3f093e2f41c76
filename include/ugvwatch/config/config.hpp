// Every setting of ugvwatchd, grouped as in the TOML file (one struct per [section]). Defaults are
// the values of Fotiadis et al., Sensors 2013, where the paper gives one; docs/configuration.md
// lists each key with its unit, range and meaning. A default-constructed Config is the
// configuration the daemon runs with when the file sets nothing. Sections that a module takes
// whole are that module's own types (camera::CameraOptions, vision::CameraGeometry, the enums);
// the rest is mapped to each module's options in src/wiring.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/camera/camera_options.hpp"
#include "ugvwatch/config/address.hpp"
#include "ugvwatch/fusion/fusion_rule.hpp"
#include "ugvwatch/pipeline/alarm_zone.hpp"
#include "ugvwatch/pipeline/shed_policy.hpp"
#include "ugvwatch/vision/camera_geometry.hpp"
#include "ugvwatch/vision/roi_method.hpp"

namespace ugvwatch::config {

struct NodeSettings {
  std::string name = "ugv1";       // "node" in every datagram
  std::string log_level = "info";  // spdlog level name
  friend bool operator==(const NodeSettings&, const NodeSettings&) = default;
};

struct LaserSettings {
  LaserAddress address;      // tcp://192.168.0.10:10940 or serial:///dev/ttyACM0
  int baud = 115200;         // serial only: the line speed (RS-232 URGs); CDC-ACM (USB) ignores it
  bool intensities = false;  // ME (ranges + intensities) instead of MD (ranges only)
  int connect_timeout_ms = 2000;
  int reply_timeout_ms = 1000;  // per handshake command
  int stale_timeout_ms = 500;   // no complete scan for this long: laser "stale" (docs/alarms.md)
  int stall_timeout_ms = 2000;  // no complete scan for this long: reconnect (after "stale")
  int reconnect_backoff_min_ms = 100;
  int reconnect_backoff_max_ms = 5000;
  // SCIP start and end step; unset: the whole range the sensor's PP reply reports (AMIN..AMAX).
  std::optional<int> first_step;
  std::optional<int> last_step;
  int cluster = 1;       // SCIP cluster count: adjacent steps merged into one reading
  int skip_scans = 0;    // SCIP scan interval: scans skipped between two sent
  friend bool operator==(const LaserSettings&, const LaserSettings&) = default;
};

using CameraBackend = camera::BackendKind;
using PixelFormat = camera::PixelFormat;
using CameraSettings = camera::CameraOptions;
using CalibrationSettings = vision::CameraGeometry;

struct SegmentationSettings {
  double jump_distance = 0.30;   // T_delta, m: larger gap between consecutive points starts a cluster
  double merge_distance = 0.30;  // m: clusters closer than this are merged (paper: the same T_delta)
  int merge_lookahead = 16;      // following clusters each is compared with for merging; 0 = all
  int min_points = 3;            // smaller clusters are dropped as noise
  double max_range = 30.0;       // m: readings beyond are ignored
  // A point is a mixed pixel (removed) when its range lies between its neighbours' and its
  // distance to each exceeds mixed_pixel_spacing_factor * range * angle_step + mixed_pixel_noise.
  bool remove_mixed_pixels = true;
  double mixed_pixel_spacing_factor = 5.0;  // tolerates surfaces up to ~78 deg of incidence
  double mixed_pixel_noise = 0.05;          // m, a little above the UTM-30LX-EW's +-30 mm
  // The vehicle's own body: [min_bearing_deg, max_bearing_deg, max_range_m] regions whose readings
  // are dropped before detection (bearing 0 ahead, positive to the left).
  std::vector<std::array<double, 3>> vehicle_mask;
  friend bool operator==(const SegmentationSettings&, const SegmentationSettings&) = default;
};

enum class LaserFeatureSet { basis, basis_dist, proposed, proposed_context };

struct LaserModelSettings {
  // Unset: the installed model, looked for beside the executable (docs/configuration.md).
  std::optional<std::string> path;
  // P_laser at or above: human (laser alone). The operating point measured on held-out real
  // recordings (docs/evaluation.md); tools/evaluate --retrain writes it into the shipped file.
  double threshold = 0.88;
  // A cluster within keep_radius of a human of the last keep_seconds is a human from P_laser >=
  // keep_threshold on (>= threshold: off); docs/laser.md, "Keeping a person".
  double keep_threshold = 0.3;
  double keep_radius = 0.5;   // m
  double keep_seconds = 0.5;  // s
  int rounds = 20;                                          // boosting rounds T (training)
  LaserFeatureSet feature_set = LaserFeatureSet::proposed;  // (training)
  friend bool operator==(const LaserModelSettings&, const LaserModelSettings&) = default;
};

using RoiMethod = vision::RoiMethod;

// Metric sizes are {height, width} in metres; pixel sizes {height, width} in pixels.
struct VisionSettings {
  bool enabled = true;
  RoiMethod method = RoiMethod::adaptive;
  std::string model = "default";  // "default": OpenCV's built-in people detector; else a file path
  std::array<double, 2> fixed_roi{2.4, 1.2};
  std::array<double, 2> roi{3.0, 1.5};
  std::array<double, 2> min_window{2.0, 1.0};
  std::array<int, 2> window_px{128, 64};
  int stride_px = 8;
  double scale_factor = 1.1;            // pyramid factor F
  double true_negative_rate = 0.99;     // p of the binomial rule
  double probability_threshold = 0.01;  // T_P
  double svm_platt_a = -3.82;
  double svm_platt_b = 0.56;
  double max_range = 15.63;  // m: farther clusters are left to the laser alone
  friend bool operator==(const VisionSettings&, const VisionSettings&) = default;
};

using FusionRule = fusion::FusionRule;

struct FusionSettings {
  FusionRule rule = FusionRule::mean;
  double threshold = 0.5;
  friend bool operator==(const FusionSettings&, const FusionSettings&) = default;
};

struct TrackingSettings {
  bool enabled = false;
  double gate_distance = 1.0;       // m: farthest detection that may update a track
  int confirm_hits = 3;             // detections before a track is reported
  int delete_misses = 20;           // cycles without a detection before a track is dropped
  double process_noise = 2.0;       // m/s^2, white-acceleration standard deviation
  double measurement_noise = 0.10;  // m, standard deviation of a cluster centroid
  // "ADDR:PORT" (a literal address) where the daemon receives the robot's odometry as UDP/JSON
  // (docs/alarms.md, "Odometry input"); "" = none, velocities are then relative to the robot.
  std::string odometry;
  friend bool operator==(const TrackingSettings&, const TrackingSettings&) = default;
};

using AlarmZone = pipeline::AlarmZone;

struct AlarmSettings {
  std::vector<UdpDestination> destinations{
      UdpDestination{{"127.0.0.1", 5600, HostKind::ipv4}, Delivery::unicast}};
  bool send_empty = false;
  double heartbeat_hz = 1.0;
  int multicast_ttl = 1;
  std::string multicast_interface;  // interface name or its IPv4 address; "" = the kernel's choice
  AlarmZone zone;
  // The alarm needs a human near the same place in confirm_hits of the last confirm_scans scans
  // (1 of 1: every human in the zone alarms at once); docs/alarms.md, "Confirmed alarms".
  int confirm_hits = 1;
  int confirm_scans = 1;
  double confirm_radius = 0.5;  // m
  friend bool operator==(const AlarmSettings&, const AlarmSettings&) = default;
};

using ShedPolicy = pipeline::ShedPolicy;

struct PipelineSettings {
  int workers = 2;
  int scan_queue = 64;
  int frame_queue = 8;
  std::optional<double> sync_tolerance_ms;  // nullopt: half a frame period (see sync_tolerance_ms())
  int max_frame_wait_ms = 20;
  ShedPolicy shed_policy = ShedPolicy::drop_oldest;
  friend bool operator==(const PipelineSettings&, const PipelineSettings&) = default;
};

struct RecordSettings {
  std::string directory;  // "" = not recording
  int fsync_interval_ms = 1000;
  friend bool operator==(const RecordSettings&, const RecordSettings&) = default;
};

struct ReplaySettings {
  std::string directory;
  double speed = 1.0;  // 1 = recorded speed, 0 = as fast as possible
  friend bool operator==(const ReplaySettings&, const ReplaySettings&) = default;
};

// The fleet output over MQTT (docs/mqtt.md): the alarm documents published to a broker.
struct MqttSettings {
  std::string url;  // "" = off; "mqtt://HOST:PORT" or "mqtts://HOST:PORT" (TLS)
  int qos_detection = 1;
  int qos_heartbeat = 0;
  std::string username;       // "" = no user name sent
  std::string password_file;  // a file holding the password; the password itself is never in the config
  std::string ca_file;        // mqtts://: the CA certificates (PEM) the broker's certificate is checked against
  std::string cert_file;      // mqtts://: a client certificate (PEM), with key_file
  std::string key_file;
  int keepalive_s = 30;
  // Detections held while the broker is away; past it the oldest are dropped (and counted).
  int queue_messages = 256;
  int reconnect_backoff_min_ms = 500;
  int reconnect_backoff_max_ms = 10000;
  friend bool operator==(const MqttSettings&, const MqttSettings&) = default;
};

// The daemon's debug stream for `ugvwatch view` (docs/view.md, "A running daemon"): what each cycle
// saw and decided, and small camera images, as UDP datagrams to a loopback port.
struct ViewSettings {
  // "" = off; a loopback "HOST:PORT" (127.0.0.0/8 or [::1]), where `ugvwatch view` listens.
  std::string stream;
  double image_hz = 5.0;  // camera images a second at most, 0 = none
  int image_width = 320;  // images wider than this are scaled down to it
  friend bool operator==(const ViewSettings&, const ViewSettings&) = default;
};

struct Config {
  NodeSettings node;
  LaserSettings laser;
  CameraSettings camera;
  CalibrationSettings calibration;
  SegmentationSettings segmentation;
  LaserModelSettings laser_model;
  VisionSettings vision;
  FusionSettings fusion;
  TrackingSettings tracking;
  AlarmSettings alarm;
  MqttSettings mqtt;
  ViewSettings view;
  PipelineSettings pipeline;
  RecordSettings record;
  ReplaySettings replay;
  friend bool operator==(const Config&, const Config&) = default;
};

// The synchroniser's tolerance: pipeline.sync_tolerance_ms if set, else half of a frame period.
[[nodiscard]] double sync_tolerance_ms(const Config& config);

// The names used in the file ("dc1394", "mean", ...).
[[nodiscard]] std::string_view to_string(CameraBackend value);
[[nodiscard]] std::string_view to_string(PixelFormat value);
[[nodiscard]] std::string_view to_string(LaserFeatureSet value);
[[nodiscard]] std::string_view to_string(RoiMethod value);
[[nodiscard]] std::string_view to_string(FusionRule value);
[[nodiscard]] std::string_view to_string(ShedPolicy value);

}  // namespace ugvwatch::config
