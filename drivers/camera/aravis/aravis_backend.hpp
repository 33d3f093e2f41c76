// GenICam cameras through Aravis: GigE Vision and USB3 Vision.
#pragma once

#include <memory>

#include "ugvwatch/camera/camera_backend.hpp"
#include "ugvwatch/camera/camera_options.hpp"

namespace ugvwatch::camera {

// `settings.id`: an IPv4 address, an Aravis device id ("Vendor-Model-Serial"), or "" for the first
// camera Aravis finds.
std::unique_ptr<CameraBackend> make_aravis_backend(const CameraOptions& settings);

}  // namespace ugvwatch::camera
