// Video4Linux2 capture devices (UVC webcams, frame grabbers), memory-mapped streaming.
#pragma once

#include <memory>

#include "ugvwatch/camera/camera_backend.hpp"
#include "ugvwatch/camera/camera_options.hpp"

namespace ugvwatch::camera {

// `settings.id`: a device path such as /dev/video0, or "" for the first capture device.
std::unique_ptr<CameraBackend> make_v4l2_backend(const CameraOptions& settings);

}  // namespace ugvwatch::camera
