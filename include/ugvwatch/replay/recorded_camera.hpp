// camera.backend = "replay": the frames of a recording's camera.rec as if a camera sent them now,
// for a live or simulated laser to pair with (docs/cameras.md, "Recorded camera"). Each frame is
// delivered when it is due by its recorded arrival time, at `speed` (0 = as fast as possible),
// stamped with the time it is delivered (the exposure the recorded interval before). At the end
// the recording starts over, one frame interval later, so the stream goes on like a camera's.
// A missing or damaged recording is a camera that is "down" with the reason, tried again with
// back-off, as a live camera that is not there.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>

#include "ugvwatch/camera/camera.hpp"

namespace ugvwatch::replay {

[[nodiscard]] std::unique_ptr<camera::Camera> make_recorded_camera(std::filesystem::path recording,
                                                                   double speed,
                                                                   std::chrono::milliseconds stale_after,
                                                                   camera::CameraCallbacks callbacks,
                                                                   const camera::CameraTiming& timing = {});

}  // namespace ugvwatch::replay
