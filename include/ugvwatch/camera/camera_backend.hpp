// What a backend provides to the driver loop every camera shares: a way to open the camera, and an
// open camera to take frames from. Both are used on the driver thread only. The loop (back-off,
// seq, stale and lost detection, state reports) is make_threaded_camera's; the live backends are
// in this library, the recording's (camera.backend = "replay") in the replay library.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "ugvwatch/camera/camera.hpp"
#include "ugvwatch/frame.hpp"

namespace ugvwatch::camera {

// Four outcomes, two of them normal (a frame, a timeout): not a value-or-error.
struct GrabResult {
  enum class Kind {
    frame,      // `frame` holds a new mono8 frame with host_ns and received_ns set
    timeout,    // nothing arrived within the timeout
    bad_frame,  // a frame arrived but could not be converted; `reason` says why
    lost,       // the camera is gone or failed: close it and open it again; `reason` says why
  };
  Kind kind = Kind::timeout;
  // Frames the device lost since the previous result (incomplete transfers, counter gaps). The
  // driver's seq advances over them, so a consumer sees the gap.
  std::uint64_t dropped = 0;
  std::string reason;
};

class OpenCamera {
 public:
  virtual ~OpenCamera() = default;
  // Waits at most `timeout` for the next frame and converts it into `frame` (reusing its buffer).
  virtual GrabResult grab(std::chrono::milliseconds timeout, Frame& frame) = 0;
  // Called before the driver closes a camera that failed or went silent: closing should then not
  // wait for the device to answer.
  virtual void abandon() {}
};

class CameraBackend {
 public:
  virtual ~CameraBackend() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  // Opens and starts streaming. A long search should look at `stop_requested` now and then and
  // give up early when it is set. The error names the backend and the id, e.g. "aravis: no camera ...".
  virtual Result<std::unique_ptr<OpenCamera>> open(const std::atomic<bool>& stop_requested) = 0;
};

// A camera driven by the shared loop: opened with back-off on its own thread, `stale_after`
// without a frame makes it "stale", CameraTiming::lost_after reopens it.
std::unique_ptr<Camera> make_threaded_camera(std::unique_ptr<CameraBackend> backend, CameraCallbacks callbacks,
                                             std::chrono::milliseconds stale_after, const CameraTiming& timing = {});

}  // namespace ugvwatch::camera
