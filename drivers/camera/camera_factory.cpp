#include <fmt/format.h>

#include <cctype>
#include <cmath>

#include "aravis/aravis_backend.hpp"
#include "dc1394/dc1394_backend.hpp"
#include "threaded_camera.hpp"
#include "ugvwatch/camera/camera.hpp"
#include "v4l2/v4l2_backend.hpp"

namespace ugvwatch::camera {

namespace {

Status check_settings(const CameraOptions& s) {
  const std::string_view backend = backend_kind_name(s.backend);
  if (s.width <= 0 || s.height <= 0) {
    return error_message(
        fmt::format("{}: camera size {}x{}: width and height must be positive", backend, s.width, s.height));
  }
  if (!std::isfinite(s.fps) || s.fps <= 0.0)
    return error_message(fmt::format("{}: camera fps {} must be positive", backend, s.fps));
  if (s.stale_timeout_ms <= 0) {
    return error_message(
        fmt::format("{}: stale_timeout_ms {} must be positive", backend, s.stale_timeout_ms));
  }
  if (s.backend == BackendKind::v4l2 && !s.id.empty() && s.id.front() != '/') {
    return error_message(fmt::format("v4l2: camera id '{}' is not a device path such as /dev/video0", s.id));
  }
  if (s.backend == BackendKind::dc1394 && !s.id.empty() && !parse_dc1394_guid(s.id)) {
    return error_message(fmt::format(
        "dc1394: camera id '{}' is not a GUID of 1 to 16 hexadecimal digits (e.g. 00b09d0100a1b2c3)", s.id));
  }
  return {};
}

}  // namespace

std::unique_ptr<Camera> make_threaded_camera(std::unique_ptr<CameraBackend> backend, CameraCallbacks callbacks,
                                             std::chrono::milliseconds stale_after, const CameraTiming& timing) {
  return std::make_unique<ThreadedCamera>(std::move(backend), std::move(callbacks), stale_after, timing);
}

Result<std::unique_ptr<Camera>> make_camera(const CameraOptions& settings, CameraCallbacks callbacks,
                                            const CameraTiming& timing) {
  if (settings.backend == BackendKind::none) return std::unique_ptr<Camera>();
  if (settings.backend == BackendKind::replay) {
    return error_message(
        "camera backend 'replay' is not a live camera: its frames come from the recording "
        "(make_recorded_camera)");
  }
  if (auto checked = check_settings(settings); !checked) return checked.errors();

  std::unique_ptr<CameraBackend> backend;
  switch (settings.backend) {
    case BackendKind::aravis:
      backend = make_aravis_backend(settings);
      break;
    case BackendKind::v4l2:
      backend = make_v4l2_backend(settings);
      break;
    case BackendKind::dc1394:
      backend = make_dc1394_backend(settings);
      break;
    case BackendKind::replay:
    case BackendKind::none:
      return std::unique_ptr<Camera>();
  }
  return make_threaded_camera(std::move(backend), std::move(callbacks),
                              std::chrono::milliseconds(settings.stale_timeout_ms), timing);
}

}  // namespace ugvwatch::camera
