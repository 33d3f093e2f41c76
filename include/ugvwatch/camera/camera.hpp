// A camera as the daemon sees it: frames (mono8, stamped with the middle of the exposure in
// CLOCK_REALTIME) on the driver's own thread, a health state for the heartbeat, and counters.
// Every live backend opens the device, streams, and on any fault (missing camera, camera gone,
// stream stalled) reports "down", waits with exponential back-off and tries again, for ever:
// a camera may be plugged in after the daemon started.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "ugvwatch/camera/camera_options.hpp"
#include "ugvwatch/common/result.hpp"
#include "ugvwatch/common/sensor_state.hpp"
#include "ugvwatch/frame.hpp"

namespace ugvwatch::camera {

struct CameraCounters {
  std::uint64_t frames = 0;             // delivered to the frame callback
  std::uint64_t dropped_frames = 0;     // lost by the camera, the transport or the kernel (seq gaps)
  std::uint64_t reconnects = 0;         // successful opens after the first one
  std::uint64_t open_failures = 0;      // attempts to open the camera that failed
  std::uint64_t conversion_errors = 0;  // frames whose pixels could not be made mono8 (not delivered)
};

struct CameraCallbacks {
  // On the driver's thread, once per frame. Must not block: copy the frame out and return. The
  // frame (and its pixel buffer, reused for the next frame) is only valid during the call.
  std::function<void(const Frame&)> on_frame;
  // On the driver's thread, on every change of state, and while down whenever the reason changes
  // (the camera vanished, then cannot be found), with a sentence saying why.
  std::function<void(SensorState state, std::string_view reason)> on_state;
};

// Watchdog and retry policy of the live backends. The defaults suit the daemon; tests shorten them.
struct CameraTiming {
  // Longest single wait of the driver thread for a frame; it bounds how long stop() takes.
  std::chrono::milliseconds grab_timeout{100};
  // An open camera that delivers nothing for this long is closed and opened again ("down").
  std::chrono::milliseconds lost_after{2000};
  std::chrono::milliseconds backoff_min{200};
  std::chrono::milliseconds backoff_max{5000};
};

class Camera {
 public:
  virtual ~Camera() = default;
  Camera() = default;
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  // Starts the driver thread; the camera is opened there. Calling it twice is harmless.
  virtual void start() = 0;
  // Stops streaming, closes the device and joins the thread. Bounded by CameraTiming::grab_timeout
  // plus the longest blocking call of the backend (see docs/cameras.md). Calling it again is harmless.
  virtual void stop() = 0;

  [[nodiscard]] virtual CameraCounters counters() const = 0;
  [[nodiscard]] virtual SensorState state() const = 0;
  // The backend's name as in the configuration ("aravis", "v4l2", "dc1394", "replay", "sim").
  [[nodiscard]] virtual std::string_view backend() const = 0;
};

// What make_camera gives: a camera, or the reason why the settings cannot make one. For backend
// "none" both are empty: no camera, the heartbeat reports "off".
// Builds the camera of the configured backend, not yet started. Fails only on settings that can
// never work (an id of the wrong form, the "replay" backend, which is no device: see
// make_recorded_camera); a camera that is merely absent is not an error here: the driver reports it as
// "down" and keeps looking. Backend "none" succeeds with no camera.
Result<std::unique_ptr<Camera>> make_camera(const CameraOptions& settings, CameraCallbacks callbacks,
                                            const CameraTiming& timing = {});

}  // namespace ugvwatch::camera
