// What a camera backend is asked for: which backend, which device, and the image it must deliver.
// The camera module owns these types; the configuration's [camera] section is made of them
// (docs/configuration.md, [camera]).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace ugvwatch::camera {

enum class BackendKind { dc1394, aravis, v4l2, replay, none };

enum class PixelFormat {
  mono8,
  mono16,
  rgb8,
  bgr8,
  yuyv,
  bayer_rggb8,
  bayer_grbg8,
  bayer_gbrg8,
  bayer_bggr8
};

// The spellings of the configuration file, which the backends' messages use too.
inline constexpr std::array<std::pair<BackendKind, std::string_view>, 5> backend_kind_names{{
    {BackendKind::dc1394, "dc1394"},
    {BackendKind::aravis, "aravis"},
    {BackendKind::v4l2, "v4l2"},
    {BackendKind::replay, "replay"},
    {BackendKind::none, "none"},
}};

inline constexpr std::array<std::pair<PixelFormat, std::string_view>, 9> pixel_format_names{{
    {PixelFormat::mono8, "mono8"},
    {PixelFormat::mono16, "mono16"},
    {PixelFormat::rgb8, "rgb8"},
    {PixelFormat::bgr8, "bgr8"},
    {PixelFormat::yuyv, "yuyv"},
    {PixelFormat::bayer_rggb8, "bayer_rggb8"},
    {PixelFormat::bayer_grbg8, "bayer_grbg8"},
    {PixelFormat::bayer_gbrg8, "bayer_gbrg8"},
    {PixelFormat::bayer_bggr8, "bayer_bggr8"},
}};

[[nodiscard]] constexpr std::string_view backend_kind_name(BackendKind kind) {
  for (const auto& [candidate, name] : backend_kind_names)
    if (candidate == kind) return name;
  return "?";
}

[[nodiscard]] constexpr std::string_view pixel_format_name(PixelFormat format) {
  for (const auto& [candidate, name] : pixel_format_names)
    if (candidate == format) return name;
  return "?";
}

struct CameraOptions {
  BackendKind backend = BackendKind::dc1394;
  std::string id;  // GUID, Aravis device id or IP, V4L2 device path; "" = first camera found
  int width = 752;
  int height = 480;
  double fps = 60.0;
  PixelFormat pixel_format = PixelFormat::mono8;
  std::optional<double> exposure_us;  // nullopt = "auto"
  std::optional<double> gain_db;      // nullopt = "auto"
  int stale_timeout_ms = 500;         // no frame for this long: camera "stale"
  friend bool operator==(const CameraOptions&, const CameraOptions&) = default;
};

}  // namespace ugvwatch::camera
