#include "consistency.hpp"

#include <initializer_list>
#include <utility>

#include "toml_text.hpp"

namespace ugvwatch::config::detail {
namespace {

// The error is placed at the first involved key that was written, phrased from that key's side.
class ConsistencyReport {
 public:
  ConsistencyReport(const KeyLocations& located, ErrorList& errors) : located_(located), errors_(errors) {}

  void add(std::initializer_list<std::pair<std::string_view, std::string>> key_messages) {
    for (const auto& [key, message] : key_messages) {
      const auto found = located_.find(key);
      if (found != located_.end()) {
        errors_.add(found->second, std::string(key), message);
        return;
      }
    }
    // Only defaults involved: cannot happen with consistent defaults, but never stay silent.
    errors_.add_unlocated(std::string(key_messages.begin()->first), key_messages.begin()->second);
  }

 private:
  const KeyLocations& located_;
  ErrorList& errors_;
};

std::string metres(const std::array<double, 2>& size) {
  return plain_number(size[0]) + " x " + plain_number(size[1]) + " m";
}

std::string pixels(const std::array<int, 2>& size) {
  return "[" + std::to_string(size[0]) + ", " + std::to_string(size[1]) + "]";
}

}  // namespace

void check_consistency(const Config& c, const KeyLocations& located, ErrorList& errors) {
  ConsistencyReport report(located, errors);
  const auto n = [](auto value) { return std::to_string(value); };

  // `low_key` must not exceed `high_key`; both keys are named, each from its own side.
  const auto ordered = [&](const std::string& low_key, auto low, const std::string& high_key, auto high,
                           const std::string& why = "") {
    if (low <= high) return;
    report.add({{low_key, n(low) + " is greater than " + high_key + " (" + n(high) + ")" + why},
                {high_key, n(high) + " is less than " + low_key + " (" + n(low) + ")"}});
  };

  const auto& laser = c.laser;
  ordered("laser.reconnect_backoff_min_ms", laser.reconnect_backoff_min_ms, "laser.reconnect_backoff_max_ms",
          laser.reconnect_backoff_max_ms);
  if (laser.first_step && laser.last_step)
    ordered("laser.first_step", *laser.first_step, "laser.last_step", *laser.last_step);
  ordered("alarm.confirm_hits", c.alarm.confirm_hits, "alarm.confirm_scans", c.alarm.confirm_scans,
          ": hits are counted among those scans");

  const auto& m = c.mqtt;
  ordered("mqtt.reconnect_backoff_min_ms", m.reconnect_backoff_min_ms, "mqtt.reconnect_backoff_max_ms",
          m.reconnect_backoff_max_ms);
  if (!m.password_file.empty() && m.username.empty())
    report.add({{"mqtt.password_file", "is set, but mqtt.username is empty: a password needs a user name"},
                {"mqtt.username", "is empty, but mqtt.password_file is set: a password needs a user name"}});
  if (m.cert_file.empty() != m.key_file.empty())
    report.add({{m.cert_file.empty() ? "mqtt.key_file" : "mqtt.cert_file",
                 m.cert_file.empty() ? "is set without mqtt.cert_file: a client certificate needs both"
                                     : "is set without mqtt.key_file: a client certificate needs both"}});
  const bool tls = m.url.starts_with("mqtts://");
  for (const auto& [key, value] : {std::pair<std::string_view, const std::string&>{"mqtt.ca_file", m.ca_file},
                                   {"mqtt.cert_file", m.cert_file},
                                   {"mqtt.key_file", m.key_file}}) {
    if (!value.empty() && !tls)
      report.add({{key, "is only used with TLS: mqtt.url must start with \"mqtts://\""},
                  {"mqtt.url", "is not mqtts://, but " + std::string(key) + " is set"}});
  }

  if (c.camera.backend == CameraBackend::replay && c.replay.directory.empty())
    report.add({{"camera.backend", "\"replay\" needs replay.directory (the recording to play)"},
                {"replay.directory", "is empty, but camera.backend = \"replay\" needs it"}});

  // A principal point outside the image means the calibration belongs to another resolution.
  const auto& k = c.calibration;
  if (k.cx > c.camera.width)
    report.add({{"calibration.cx",
                 plain_number(k.cx) + " lies outside the image (camera.width = " + n(c.camera.width) + ")"},
                {"camera.width", n(c.camera.width) + " is less than calibration.cx (" + plain_number(k.cx) +
                                     "): the calibration is for another image size"}});
  if (k.cy > c.camera.height)
    report.add({{"calibration.cy",
                 plain_number(k.cy) + " lies outside the image (camera.height = " + n(c.camera.height) + ")"},
                {"camera.height", n(c.camera.height) + " is less than calibration.cy (" + plain_number(k.cy) +
                                      "): the calibration is for another image size"}});

  const auto& v = c.vision;
  if (v.min_window[0] > v.roi[0] || v.min_window[1] > v.roi[1])
    report.add(
        {{"vision.min_window", metres(v.min_window) + " does not fit in vision.roi (" + metres(v.roi) + ")"},
         {"vision.roi",
          metres(v.roi) + " is smaller than vision.min_window (" + metres(v.min_window) + ")"}});

  // cv::HOGDescriptor moves its 16 px blocks by 8 px: the window and its stride are multiples of 8.
  if (v.window_px[0] % 8 != 0 || v.window_px[1] % 8 != 0)
    report.add(
        {{"vision.window_px", pixels(v.window_px) + " is not a multiple of the 8 px HOG block stride"}});
  else if (v.model == "default" && v.window_px != std::array<int, 2>{128, 64})
    report.add(
        {{"vision.window_px", pixels(v.window_px) +
                                  " does not fit vision.model = \"default\" (OpenCV's people detector uses "
                                  "[128, 64] windows)"},
         {"vision.model", "\"default\" (OpenCV's people detector) needs vision.window_px = [128, 64], not " +
                              pixels(v.window_px)}});
  if (v.stride_px % 8 != 0)
    report.add({{"vision.stride_px", n(v.stride_px) + " is not a multiple of the 8 px HOG block stride"}});
}

}  // namespace ugvwatch::config::detail
