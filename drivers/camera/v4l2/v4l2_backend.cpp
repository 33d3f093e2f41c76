#include "v4l2_backend.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "frame_timing.hpp"
#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/camera/mono8_converter.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::camera {

namespace {

constexpr std::string_view kV4l2Name = "v4l2";
constexpr std::uint32_t kBufferCount = 4;
constexpr std::int64_t kExposureRefreshNs = 1'000'000'000;

// Formats in order of preference: the ones that need the least work to become mono8 first.
struct Candidate {
  std::uint32_t fourcc;
  SourceFormat format;
  std::string_view name;
};
constexpr std::array<Candidate, 4> kCandidates{{
    {V4L2_PIX_FMT_GREY, SourceFormat::mono8, "GREY"},
    {V4L2_PIX_FMT_Y16, SourceFormat::mono16_le, "Y16"},
    {V4L2_PIX_FMT_YUYV, SourceFormat::yuyv, "YUYV"},
    {V4L2_PIX_FMT_MJPEG, SourceFormat::mjpeg, "MJPEG"},
}};

std::string fourcc_text(std::uint32_t code) {
  std::string text;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((code >> (8 * i)) & 0xff);
    text += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return text;
}

int xioctl(int fd, unsigned long request, void* arg) {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

std::string errno_text() {
  return std::strerror(errno);
}

struct MappedBuffer {
  void* start = MAP_FAILED;
  std::size_t length = 0;
};

class V4l2OpenCamera final : public OpenCamera {
 public:
  V4l2OpenCamera(std::string path, const CameraOptions& settings)
      : path_(std::move(path)), settings_(settings) {}

  ~V4l2OpenCamera() override {
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      xioctl(fd_, VIDIOC_STREAMOFF, &type);
    }
    for (auto& b : buffers_) {
      if (b.start != MAP_FAILED) ::munmap(b.start, b.length);
    }
    if (fd_ >= 0) ::close(fd_);
  }

  // Fails with the sentence why the camera cannot stream.
  Status start() {
    fd_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      if (errno == ENOENT || errno == ENODEV || errno == ENXIO) {
        return error_message(fmt::format("v4l2: no camera '{}' found: {}", path_, errno_text()));
      }
      return error_message(fmt::format("v4l2: cannot open camera '{}': {}", path_, errno_text()));
    }
    v4l2_capability cap{};
    if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
      return error_message(
          fmt::format("v4l2: '{}' is not a V4L2 device (VIDIOC_QUERYCAP: {})", path_, errno_text()));
    }
    card_ = escape_bytes(reinterpret_cast<const char*>(cap.card));  // the driver's string, logged
    const std::uint32_t caps =
        (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
    if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0 || (caps & V4L2_CAP_STREAMING) == 0) {
      return error_message(
          fmt::format("v4l2: '{}' ({}) is not a streaming video capture device", path_, card_));
    }
    if (auto e = choose_format(); !e) return e;
    frame_rate();
    exposure_and_gain();
    if (auto e = map_buffers(); !e) return e;
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
      return error_message(fmt::format("v4l2: camera '{}': VIDIOC_STREAMON failed: {}", path_, errno_text()));
    }
    streaming_ = true;
    refresh_exposure();
    spdlog::info("v4l2: camera '{}' ({}) streaming {} {}x{} at {:.1f} fps", path_, card_,
                 fourcc_text(fourcc_), width_, height_, fps_);
    return {};
  }

  GrabResult grab(std::chrono::milliseconds timeout, Frame& frame) override {
    GrabResult result;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (ready < 0) {
      if (errno == EINTR) return result;
      return lost(result, fmt::format("poll failed: {}", errno_text()));
    }
    if (ready == 0) return result;

    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &buf) < 0) {
      if (errno == EAGAIN) return result;
      // ENODEV: unplugged; anything else leaves the stream in an unknown state as well.
      return lost(result, fmt::format("VIDIOC_DQBUF failed: {}", errno_text()));
    }
    const std::int64_t received_ns = realtime_ns();
    result.dropped = gaps_.lost_before(buf.sequence);
    if ((buf.flags & V4L2_BUF_FLAG_ERROR) != 0 || buf.index >= buffers_.size()) {
      ++result.dropped;  // the driver marks a frame it could not capture completely
    } else {
      convert(buf, received_ns, frame, result);
    }
    if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0)
      return lost(result, fmt::format("VIDIOC_QBUF failed: {}", errno_text()));
    return result;
  }

 private:
  GrabResult& lost(GrabResult& result, std::string_view why) {
    result.kind = GrabResult::Kind::lost;
    result.reason = fmt::format("v4l2: camera '{}': {}", path_, why);
    return result;
  }

  Status choose_format() {
    std::vector<std::uint32_t> offered;
    v4l2_fmtdesc desc{};
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    for (desc.index = 0; xioctl(fd_, VIDIOC_ENUM_FMT, &desc) == 0; ++desc.index)
      offered.push_back(desc.pixelformat);
    const Candidate* chosen = nullptr;
    for (const auto& c : kCandidates) {
      if (std::find(offered.begin(), offered.end(), c.fourcc) != offered.end()) {
        chosen = &c;
        break;
      }
    }
    if (chosen == nullptr) {
      std::string list;
      for (auto code : offered) list += (list.empty() ? "" : ", ") + fourcc_text(code);
      return error_message(
          fmt::format("v4l2: camera '{}' ({}) offers none of GREY, Y16, YUYV, MJPEG (it offers: {})", path_,
                      card_, list.empty() ? "nothing" : list));
    }
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.width = static_cast<std::uint32_t>(settings_.width);
    f.fmt.pix.height = static_cast<std::uint32_t>(settings_.height);
    f.fmt.pix.pixelformat = chosen->fourcc;
    f.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &f) < 0) {
      return error_message(fmt::format("v4l2: camera '{}': VIDIOC_S_FMT {} {}x{} failed: {}", path_,
                                       chosen->name, settings_.width, settings_.height, errno_text()));
    }
    if (f.fmt.pix.pixelformat != chosen->fourcc) {
      return error_message(fmt::format("v4l2: camera '{}' replaced format {} by {}", path_, chosen->name,
                                       fourcc_text(f.fmt.pix.pixelformat)));
    }
    fourcc_ = chosen->fourcc;
    format_ = chosen->format;
    width_ = static_cast<int>(f.fmt.pix.width);
    height_ = static_cast<int>(f.fmt.pix.height);
    stride_ = f.fmt.pix.bytesperline;
    image_bytes_ = f.fmt.pix.sizeimage;
    if (width_ != settings_.width || height_ != settings_.height) {
      spdlog::warn("v4l2: camera '{}' has no {}x{} {}; using {}x{}", path_, settings_.width, settings_.height,
                   chosen->name, width_, height_);
    }
    if (stride_ == 0 && format_ != SourceFormat::mjpeg)
      stride_ = static_cast<std::uint32_t>(width_) * *bytes_per_pixel(format_);
    return {};
  }

  void frame_rate() {
    fps_ = settings_.fps;
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_G_PARM, &parm) < 0 ||
        (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) == 0) {
      spdlog::warn("v4l2: camera '{}' cannot set its frame rate; it runs at its own, not {} fps", path_,
                   settings_.fps);
      return;
    }
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator =
        static_cast<std::uint32_t>(std::lround(settings_.fps * 1000.0));
    if (xioctl(fd_, VIDIOC_S_PARM, &parm) < 0) {
      spdlog::warn("v4l2: camera '{}': VIDIOC_S_PARM {} fps failed: {}", path_, settings_.fps, errno_text());
      return;
    }
    const auto& t = parm.parm.capture.timeperframe;
    if (t.numerator > 0 && t.denominator > 0) fps_ = double(t.denominator) / double(t.numerator);
    if (std::abs(fps_ - settings_.fps) > 0.01 * settings_.fps) {
      spdlog::warn("v4l2: camera '{}' runs at {:.2f} fps instead of {}", path_, fps_, settings_.fps);
    }
  }

  bool set_control(std::uint32_t id, std::int32_t value) {
    v4l2_control c{id, value};
    return xioctl(fd_, VIDIOC_S_CTRL, &c) == 0;
  }

  void exposure_and_gain() {
    if (settings_.exposure_us) {
      // V4L2_CID_EXPOSURE_ABSOLUTE counts in units of 100 µs.
      const auto units = static_cast<std::int32_t>(std::max(1L, std::lround(*settings_.exposure_us / 100.0)));
      if (!set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL) ||
          !set_control(V4L2_CID_EXPOSURE_ABSOLUTE, units)) {
        spdlog::warn("v4l2: camera '{}': cannot set a manual exposure of {} us: {}", path_,
                     *settings_.exposure_us, errno_text());
      }
    } else if (!set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_AUTO) &&
               !set_control(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_APERTURE_PRIORITY)) {
      spdlog::warn("v4l2: camera '{}' has no automatic exposure; it keeps its current exposure", path_);
    }
    if (settings_.gain_db) {
      set_control(V4L2_CID_AUTOGAIN, 0);
      spdlog::warn(
          "v4l2: camera '{}': V4L2 gain has no unit, so gain_db = {} cannot be applied; gain left as is",
          path_, *settings_.gain_db);
    } else if (!set_control(V4L2_CID_AUTOGAIN, 1)) {
      spdlog::debug("v4l2: camera '{}' has no automatic gain control", path_);
    }
  }

  Status map_buffers() {
    v4l2_requestbuffers req{};
    req.count = kBufferCount;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) {
      return error_message(fmt::format(
          "v4l2: camera '{}' cannot stream to mapped buffers (VIDIOC_REQBUFS: {})", path_, errno_text()));
    }
    if (req.count < 2)
      return error_message(fmt::format("v4l2: camera '{}' granted only {} buffer(s)", path_, req.count));
    buffers_.resize(req.count);
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer buf{};
      buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf.memory = V4L2_MEMORY_MMAP;
      buf.index = i;
      if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) < 0) {
        return error_message(
            fmt::format("v4l2: camera '{}': VIDIOC_QUERYBUF {} failed: {}", path_, i, errno_text()));
      }
      buffers_[i].length = buf.length;
      buffers_[i].start = ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
      if (buffers_[i].start == MAP_FAILED) {
        return error_message(
            fmt::format("v4l2: camera '{}': mapping buffer {} failed: {}", path_, i, errno_text()));
      }
      if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) {
        return error_message(
            fmt::format("v4l2: camera '{}': VIDIOC_QBUF {} failed: {}", path_, i, errno_text()));
      }
    }
    return {};
  }

  void refresh_exposure() {
    exposure_read_mono_ns_ = monotonic_ns();
    v4l2_control c{V4L2_CID_EXPOSURE_ABSOLUTE, 0};
    if (xioctl(fd_, VIDIOC_G_CTRL, &c) == 0 && c.value > 0) {
      exposure_ns_ = std::int64_t{c.value} * 100'000;
    } else {
      exposure_ns_ = static_cast<std::int64_t>(0.5e9 / std::max(fps_, 1.0));  // unknown: half a frame period
    }
  }

  void convert(const v4l2_buffer& buf, std::int64_t received_ns, Frame& frame, GrabResult& result) {
    const auto& mapped = buffers_[buf.index];
    const std::size_t used =
        std::min<std::size_t>(buf.bytesused != 0 ? buf.bytesused : image_bytes_, mapped.length);
    SourceImage image{
        format_, width_, height_, stride_, {static_cast<const std::uint8_t*>(mapped.start), used}};
    if (auto converted = converter_.convert(image, frame); !converted) {
      result.kind = GrabResult::Kind::bad_frame;
      result.reason = fmt::format("v4l2: camera '{}': {}", path_, converted.error_text());
      return;
    }
    if (!settings_.exposure_us && monotonic_ns() - exposure_read_mono_ns_ > kExposureRefreshNs)
      refresh_exposure();
    const double period_ns = 1e9 / std::max(fps_, 1.0);
    // Only an end-of-frame stamp includes the transfer; a USB 2.0 link bounds how fast it can be.
    const auto transfer_ns = static_cast<std::int64_t>(
        std::min(period_ns, 1e9 * static_cast<double>(used) / kUsb2IsochronousBytesPerSecond));
    const std::uint32_t clock = buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK;
    const bool start_of_exposure =
        (buf.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
    if (clock == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
      const std::int64_t stamp =
          std::int64_t{buf.timestamp.tv_sec} * 1'000'000'000 + std::int64_t{buf.timestamp.tv_usec} * 1000;
      // The offset now, not at open: it follows NTP adjustments and steps of CLOCK_REALTIME.
      const std::int64_t offset = realtime_ns() - monotonic_ns();
      frame.host_ns = v4l2_exposure_middle_ns(stamp, start_of_exposure, exposure_ns_, transfer_ns, offset);
    } else {
      // No usable device stamp: the arrival, less the transfer and half the exposure.
      frame.host_ns = v4l2_exposure_middle_ns(received_ns, false, exposure_ns_, transfer_ns, 0);
    }
    frame.received_ns = received_ns;
    result.kind = GrabResult::Kind::frame;
  }

  std::string path_;
  const CameraOptions& settings_;
  int fd_ = -1;
  std::string card_;
  bool streaming_ = false;
  std::uint32_t fourcc_ = 0;
  SourceFormat format_ = SourceFormat::mono8;
  int width_ = 0;
  int height_ = 0;
  std::size_t stride_ = 0;
  std::size_t image_bytes_ = 0;
  double fps_ = 0.0;
  std::int64_t exposure_ns_ = 0;
  std::int64_t exposure_read_mono_ns_ = 0;
  std::vector<MappedBuffer> buffers_;
  FrameCounterGaps gaps_{std::uint64_t{1} << 32, 0};
  Mono8Converter converter_;
};

class V4l2Backend final : public CameraBackend {
 public:
  explicit V4l2Backend(CameraOptions settings) : settings_(std::move(settings)) {}
  [[nodiscard]] std::string_view name() const override { return kV4l2Name; }

  Result<std::unique_ptr<OpenCamera>> open(const std::atomic<bool>& /*stop_requested*/) override {
    std::vector<std::string> paths;
    if (!settings_.id.empty()) {
      paths.push_back(settings_.id);
    } else {
      for (int i = 0; i < 64; ++i) {
        std::string p = fmt::format("/dev/video{}", i);
        std::error_code ec;
        if (std::filesystem::exists(p, ec)) paths.push_back(std::move(p));
      }
      if (paths.empty()) return error_message("v4l2: no camera found (no /dev/video* device)");
    }
    std::string error;
    for (const auto& path : paths) {
      auto camera = std::make_unique<V4l2OpenCamera>(path, settings_);
      const auto started = camera->start();
      if (started) return std::unique_ptr<OpenCamera>(std::move(camera));
      error = started.error_text();
    }
    if (settings_.id.empty()) error = "v4l2: no camera found among /dev/video*: " + error;
    return error_message(std::move(error));
  }

 private:
  CameraOptions settings_;
};

}  // namespace

std::unique_ptr<CameraBackend> make_v4l2_backend(const CameraOptions& settings) {
  return std::make_unique<V4l2Backend>(settings);
}

}  // namespace ugvwatch::camera
