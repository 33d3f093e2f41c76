// IIDC cameras (FireWire, and USB through libdc1394) such as the paper's Point Grey Firefly MV.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "ugvwatch/camera/camera_backend.hpp"
#include "ugvwatch/camera/camera_options.hpp"

namespace ugvwatch::camera {

// A GUID as configured: 1 to 16 hexadecimal digits, optionally prefixed by 0x.
std::optional<std::uint64_t> parse_dc1394_guid(std::string_view text);

// `settings.id`: the camera's GUID, or "" for the first camera on the bus.
std::unique_ptr<CameraBackend> make_dc1394_backend(const CameraOptions& settings);

}  // namespace ugvwatch::camera
