#include "dc1394_backend.hpp"

#include <dc1394/dc1394.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "frame_timing.hpp"
#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/camera/mono8_converter.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::camera {

std::optional<std::uint64_t> parse_dc1394_guid(std::string_view text) {
  if (text.starts_with("0x") || text.starts_with("0X")) text.remove_prefix(2);
  if (text.empty() || text.size() > 16) return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

namespace {

constexpr std::string_view kDc1394Name = "dc1394";
constexpr std::uint32_t kDmaBuffers = 8;
constexpr std::int64_t kExposureRefreshNs = 1'000'000'000;

std::vector<dc1394color_coding_t> wanted_codings(PixelFormat format) {
  switch (format) {
    case PixelFormat::mono8:
      return {DC1394_COLOR_CODING_MONO8};
    case PixelFormat::mono16:
      return {DC1394_COLOR_CODING_MONO16, DC1394_COLOR_CODING_MONO8};
    case PixelFormat::rgb8:
    case PixelFormat::bgr8:
      return {DC1394_COLOR_CODING_RGB8, DC1394_COLOR_CODING_MONO8};
    case PixelFormat::yuyv:
      return {DC1394_COLOR_CODING_YUV422, DC1394_COLOR_CODING_MONO8};
    case PixelFormat::bayer_rggb8:
    case PixelFormat::bayer_grbg8:
    case PixelFormat::bayer_gbrg8:
    case PixelFormat::bayer_bggr8:
      return {DC1394_COLOR_CODING_RAW8, DC1394_COLOR_CODING_MONO8};
  }
  return {DC1394_COLOR_CODING_MONO8};
}

std::optional<SourceFormat> bayer_format(PixelFormat format) {
  switch (format) {
    case PixelFormat::bayer_rggb8:
      return SourceFormat::bayer_rggb8;
    case PixelFormat::bayer_grbg8:
      return SourceFormat::bayer_grbg8;
    case PixelFormat::bayer_gbrg8:
      return SourceFormat::bayer_gbrg8;
    case PixelFormat::bayer_bggr8:
      return SourceFormat::bayer_bggr8;
    default:
      return std::nullopt;
  }
}

std::optional<SourceFormat> filter_format(dc1394color_filter_t filter) {
  switch (filter) {
    case DC1394_COLOR_FILTER_RGGB:
      return SourceFormat::bayer_rggb8;
    case DC1394_COLOR_FILTER_GBRG:
      return SourceFormat::bayer_gbrg8;
    case DC1394_COLOR_FILTER_GRBG:
      return SourceFormat::bayer_grbg8;
    case DC1394_COLOR_FILTER_BGGR:
      return SourceFormat::bayer_bggr8;
    default:
      return std::nullopt;
  }
}

std::string error_text(dc1394error_t e) {
  return dc1394_error_get_string(e);
}

class Dc1394OpenCamera final : public OpenCamera {
 public:
  Dc1394OpenCamera(const CameraOptions& settings) : settings_(settings) {}

  ~Dc1394OpenCamera() override {
    if (camera_ != nullptr) {
      if (transmitting_) dc1394_video_set_transmission(camera_, DC1394_OFF);
      if (capturing_) dc1394_capture_stop(camera_);
      dc1394_camera_free(camera_);
    }
    if (context_ != nullptr) dc1394_free(context_);
  }

  Status start() {
    const auto wanted_guid = settings_.id.empty() ? std::nullopt : parse_dc1394_guid(settings_.id);
    const std::string not_found = settings_.id.empty()
                                      ? std::string("dc1394: no camera found")
                                      : fmt::format("dc1394: no camera '{}' found", settings_.id);
    context_ = dc1394_new();
    if (context_ == nullptr)
      return error_message(not_found + ": libdc1394 cannot be initialised (no FireWire or USB access)");
    dc1394camera_list_t* list = nullptr;
    if (const auto e = dc1394_camera_enumerate(context_, &list); e != DC1394_SUCCESS) {
      return error_message(fmt::format("{}: enumerating the bus failed: {}", not_found, error_text(e)));
    }
    std::optional<std::uint64_t> guid;
    const std::uint32_t count = list->num;
    for (std::uint32_t i = 0; i < list->num; ++i) {
      if (!wanted_guid || list->ids[i].guid == *wanted_guid) {
        guid = list->ids[i].guid;
        break;
      }
    }
    dc1394_camera_free_list(list);
    if (!guid) return error_message(fmt::format("{} ({} IIDC camera(s) on the bus)", not_found, count));
    camera_ = dc1394_camera_new(context_, *guid);
    if (camera_ == nullptr)
      return error_message(fmt::format("dc1394: camera {:016x} found but cannot be opened", *guid));
    // Vendor and model are the camera's strings: escaped for the log lines that carry the label.
    label_ = fmt::format("{:016x} ({} {})", *guid, escape_bytes(camera_->vendor ? camera_->vendor : "?"),
                         escape_bytes(camera_->model ? camera_->model : "?"));

    // A camera left streaming by a crashed process must be stopped before it is set up.
    dc1394_video_set_transmission(camera_, DC1394_OFF);
    iso_speed();
    video_mode();
    features();
    if (const auto e = dc1394_capture_setup(camera_, kDmaBuffers, DC1394_CAPTURE_FLAGS_DEFAULT);
        e != DC1394_SUCCESS) {
      return error_message(
          fmt::format("dc1394: camera {}: DMA capture setup failed: {}", label_, error_text(e)));
    }
    capturing_ = true;
    if (const auto e = dc1394_video_set_transmission(camera_, DC1394_ON); e != DC1394_SUCCESS) {
      return error_message(
          fmt::format("dc1394: camera {}: cannot start the transmission: {}", label_, error_text(e)));
    }
    transmitting_ = true;
    refresh_exposure();
    spdlog::info("dc1394: camera {} streaming at {:.1f} fps", label_, fps_);
    return {};
  }

  GrabResult grab(std::chrono::milliseconds timeout, Frame& frame) override {
    GrabResult result;
    pollfd p{dc1394_capture_get_fileno(camera_), POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (ready < 0 && errno != EINTR)
      return lost(result, fmt::format("poll failed: {}", std::strerror(errno)));
    if (ready <= 0) return result;
    dc1394video_frame_t* f = nullptr;
    if (const auto e = dc1394_capture_dequeue(camera_, DC1394_CAPTURE_POLICY_POLL, &f); e != DC1394_SUCCESS) {
      return lost(result, fmt::format("dequeuing a frame failed: {}", error_text(e)));
    }
    if (f == nullptr) return result;
    const std::int64_t received_ns = realtime_ns();
    convert(*f, received_ns, frame, result);
    if (const auto e = dc1394_capture_enqueue(camera_, f); e != DC1394_SUCCESS) {
      return lost(result, fmt::format("requeuing a frame failed: {}", error_text(e)));
    }
    return result;
  }

 private:
  GrabResult& lost(GrabResult& result, std::string_view why) {
    result.kind = GrabResult::Kind::lost;
    result.reason = fmt::format("dc1394: camera {}: {}", label_, why);
    return result;
  }
  void warn(std::string_view what) { spdlog::warn("dc1394: camera {}: {}", label_, what); }

  void iso_speed() {
    // 1394b doubles the bandwidth (S800); older cameras stay at S400 in legacy mode.
    if (camera_->bmode_capable == DC1394_TRUE &&
        dc1394_video_set_operation_mode(camera_, DC1394_OPERATION_MODE_1394B) == DC1394_SUCCESS &&
        dc1394_video_set_iso_speed(camera_, DC1394_ISO_SPEED_800) == DC1394_SUCCESS) {
      return;
    }
    dc1394_video_set_operation_mode(camera_, DC1394_OPERATION_MODE_LEGACY);
    if (dc1394_video_set_iso_speed(camera_, DC1394_ISO_SPEED_400) != DC1394_SUCCESS)
      warn("cannot set ISO speed S400");
  }

  void video_mode() {
    fps_ = settings_.fps;
    dc1394video_modes_t modes{};
    if (dc1394_video_get_supported_modes(camera_, &modes) != DC1394_SUCCESS) {
      warn("cannot list the video modes; keeping the current one");
      return;
    }
    const auto w = static_cast<std::uint32_t>(settings_.width);
    const auto h = static_cast<std::uint32_t>(settings_.height);
    for (const auto coding : wanted_codings(settings_.pixel_format)) {
      for (std::uint32_t i = 0; i < modes.num; ++i) {
        const dc1394video_mode_t mode = modes.modes[i];
        if (dc1394_is_video_mode_scalable(mode) == DC1394_TRUE) continue;
        std::uint32_t mw = 0, mh = 0;
        dc1394color_coding_t mc{};
        if (dc1394_get_image_size_from_video_mode(camera_, mode, &mw, &mh) != DC1394_SUCCESS ||
            dc1394_get_color_coding_from_video_mode(camera_, mode, &mc) != DC1394_SUCCESS)
          continue;
        if (mw == w && mh == h && mc == coding && dc1394_video_set_mode(camera_, mode) == DC1394_SUCCESS) {
          fixed_frame_rate(mode);
          return;
        }
      }
      // Format7: a region of interest of the sensor, as the Firefly MV needs for 752x480.
      for (std::uint32_t i = 0; i < modes.num; ++i) {
        const dc1394video_mode_t mode = modes.modes[i];
        if (dc1394_is_video_mode_scalable(mode) != DC1394_TRUE) continue;
        std::uint32_t mw = 0, mh = 0;
        dc1394color_codings_t codings{};
        if (dc1394_format7_get_max_image_size(camera_, mode, &mw, &mh) != DC1394_SUCCESS || mw < w ||
            mh < h || dc1394_format7_get_color_codings(camera_, mode, &codings) != DC1394_SUCCESS)
          continue;
        if (std::find(codings.codings, codings.codings + codings.num, coding) ==
            codings.codings + codings.num)
          continue;
        if (dc1394_video_set_mode(camera_, mode) == DC1394_SUCCESS &&
            dc1394_format7_set_roi(camera_, mode, coding, DC1394_USE_MAX_AVAIL,
                                   static_cast<int>((mw - w) / 2), static_cast<int>((mh - h) / 2),
                                   static_cast<int>(w), static_cast<int>(h)) == DC1394_SUCCESS) {
          scalable_frame_rate();
          return;
        }
      }
    }
    warn(fmt::format("no video mode {}x{} {}; keeping the current mode", settings_.width, settings_.height,
                     pixel_format_name(settings_.pixel_format)));
  }

  void fixed_frame_rate(dc1394video_mode_t mode) {
    dc1394framerates_t rates{};
    if (dc1394_video_get_supported_framerates(camera_, mode, &rates) != DC1394_SUCCESS || rates.num == 0) {
      warn("cannot list the frame rates of the video mode");
      return;
    }
    dc1394framerate_t best = rates.framerates[0];
    float best_fps = 0.0f;
    dc1394_framerate_as_float(best, &best_fps);
    for (std::uint32_t i = 1; i < rates.num; ++i) {
      float f = 0.0f;
      dc1394_framerate_as_float(rates.framerates[i], &f);
      if (std::abs(double(f) - settings_.fps) < std::abs(double(best_fps) - settings_.fps)) {
        best = rates.framerates[i];
        best_fps = f;
      }
    }
    if (dc1394_video_set_framerate(camera_, best) != DC1394_SUCCESS) warn("cannot set the frame rate");
    fps_ = best_fps;
    if (std::abs(fps_ - settings_.fps) > 0.01 * settings_.fps) {
      warn(fmt::format("no {} fps in this mode; using {} fps", settings_.fps, fps_));
    }
  }

  void scalable_frame_rate() {
    // Format7 runs as fast as its packet size allows; the FRAME_RATE feature slows it down.
    if (dc1394_feature_set_mode(camera_, DC1394_FEATURE_FRAME_RATE, DC1394_FEATURE_MODE_MANUAL) !=
            DC1394_SUCCESS ||
        dc1394_feature_set_absolute_control(camera_, DC1394_FEATURE_FRAME_RATE, DC1394_ON) !=
            DC1394_SUCCESS ||
        dc1394_feature_set_absolute_value(camera_, DC1394_FEATURE_FRAME_RATE,
                                          static_cast<float>(settings_.fps)) != DC1394_SUCCESS) {
      warn(fmt::format("cannot set {} fps in Format7; it runs at the rate its packet size gives",
                       settings_.fps));
    }
  }

  bool set_absolute(dc1394feature_t feature, double value) {
    return dc1394_feature_set_mode(camera_, feature, DC1394_FEATURE_MODE_MANUAL) == DC1394_SUCCESS &&
           dc1394_feature_set_absolute_control(camera_, feature, DC1394_ON) == DC1394_SUCCESS &&
           dc1394_feature_set_absolute_value(camera_, feature, static_cast<float>(value)) == DC1394_SUCCESS;
  }

  void features() {
    if (settings_.exposure_us) {
      dc1394_feature_set_mode(camera_, DC1394_FEATURE_EXPOSURE, DC1394_FEATURE_MODE_MANUAL);
      if (!set_absolute(DC1394_FEATURE_SHUTTER, *settings_.exposure_us * 1e-6)) {
        warn(fmt::format("cannot set a shutter of {} us", *settings_.exposure_us));
      }
    } else if (dc1394_feature_set_mode(camera_, DC1394_FEATURE_SHUTTER, DC1394_FEATURE_MODE_AUTO) !=
               DC1394_SUCCESS) {
      warn("no automatic shutter; it keeps its current exposure");
    } else {
      dc1394_feature_set_mode(camera_, DC1394_FEATURE_EXPOSURE, DC1394_FEATURE_MODE_AUTO);
    }
    if (settings_.gain_db) {
      if (!set_absolute(DC1394_FEATURE_GAIN, *settings_.gain_db))
        warn(fmt::format("cannot set a gain of {} dB", *settings_.gain_db));
    } else if (dc1394_feature_set_mode(camera_, DC1394_FEATURE_GAIN, DC1394_FEATURE_MODE_AUTO) !=
               DC1394_SUCCESS) {
      warn("no automatic gain; it keeps its current gain");
    }
  }

  void refresh_exposure() {
    exposure_read_mono_ns_ = monotonic_ns();
    float seconds = 0.0f;
    if (dc1394_feature_get_absolute_value(camera_, DC1394_FEATURE_SHUTTER, &seconds) == DC1394_SUCCESS &&
        seconds > 0.0f) {
      exposure_ns_ = static_cast<std::int64_t>(double(seconds) * 1e9);
    } else {
      exposure_ns_ = static_cast<std::int64_t>(0.5e9 / std::max(fps_, 1.0));  // unknown: half a frame period
    }
  }

  std::optional<SourceFormat> source_format(const dc1394video_frame_t& f) const {
    switch (f.color_coding) {
      case DC1394_COLOR_CODING_MONO8:
        // Colour IIDC cameras often send their raw mosaic as MONO8.
        return bayer_format(settings_.pixel_format).value_or(SourceFormat::mono8);
      case DC1394_COLOR_CODING_RAW8:
        if (auto b = filter_format(f.color_filter)) return b;
        return bayer_format(settings_.pixel_format);
      case DC1394_COLOR_CODING_MONO16:
        return f.little_endian == DC1394_TRUE ? SourceFormat::mono16_le : SourceFormat::mono16_be;
      case DC1394_COLOR_CODING_YUV422:
        return f.yuv_byte_order == DC1394_BYTE_ORDER_YUYV ? SourceFormat::yuyv : SourceFormat::uyvy;
      case DC1394_COLOR_CODING_RGB8:
        return SourceFormat::rgb8;
      default:
        return std::nullopt;
    }
  }

  void convert(const dc1394video_frame_t& f, std::int64_t received_ns, Frame& frame, GrabResult& result) {
    const auto format = source_format(f);
    if (!format) {
      result.kind = GrabResult::Kind::bad_frame;
      result.reason = fmt::format("dc1394: camera {} sends colour coding {}, which has no mono8 conversion",
                                  label_, static_cast<int>(f.color_coding));
      return;
    }
    const auto width = static_cast<int>(f.size[0]);
    const std::size_t stride =
        f.stride != 0 ? f.stride : static_cast<std::size_t>(width) * bytes_per_pixel(*format).value_or(1);
    SourceImage image{*format,
                      width,
                      static_cast<int>(f.size[1]),
                      stride,
                      {f.image, static_cast<std::size_t>(f.image_bytes)}};
    if (auto converted = converter_.convert(image, frame); !converted) {
      result.kind = GrabResult::Kind::bad_frame;
      result.reason = fmt::format("dc1394: camera {}: {}", label_, converted.error_text());
      return;
    }
    if (!settings_.exposure_us && monotonic_ns() - exposure_read_mono_ns_ > kExposureRefreshNs)
      refresh_exposure();
    frame.host_ns = dc1394_exposure_middle_ns(f.timestamp, f.packets_per_frame, exposure_ns_);
    frame.received_ns = received_ns;
    // The DMA ring drops frames silently when it is full; a gap in the stamps shows it.
    const double period_ns = 1e9 / std::max(fps_, 1.0);
    if (last_stamp_us_ != 0 && f.timestamp > last_stamp_us_) {
      const double gap = double(f.timestamp - last_stamp_us_) * 1000.0 / period_ns;
      if (gap > 1.5) result.dropped += static_cast<std::uint64_t>(std::lround(gap)) - 1;
    }
    last_stamp_us_ = f.timestamp;
    result.kind = GrabResult::Kind::frame;
  }

  const CameraOptions& settings_;
  dc1394_t* context_ = nullptr;
  dc1394camera_t* camera_ = nullptr;
  std::string label_;
  bool capturing_ = false;
  bool transmitting_ = false;
  double fps_ = 0.0;
  std::int64_t exposure_ns_ = 0;
  std::int64_t exposure_read_mono_ns_ = 0;
  std::uint64_t last_stamp_us_ = 0;
  Mono8Converter converter_;
};

class Dc1394Backend final : public CameraBackend {
 public:
  explicit Dc1394Backend(CameraOptions settings) : settings_(std::move(settings)) {}
  [[nodiscard]] std::string_view name() const override { return kDc1394Name; }

  Result<std::unique_ptr<OpenCamera>> open(const std::atomic<bool>& /*stop_requested*/) override {
    auto camera = std::make_unique<Dc1394OpenCamera>(settings_);
    if (auto started = camera->start(); !started) return started.errors();
    return std::unique_ptr<OpenCamera>(std::move(camera));
  }

 private:
  CameraOptions settings_;
};

}  // namespace

std::unique_ptr<CameraBackend> make_dc1394_backend(const CameraOptions& settings) {
  return std::make_unique<Dc1394Backend>(settings);
}

}  // namespace ugvwatch::camera
