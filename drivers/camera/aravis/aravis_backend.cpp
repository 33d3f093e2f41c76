#include "aravis_backend.hpp"

#include <arv.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "frame_timing.hpp"
#include "ugvwatch/common/escape.hpp"
#include "gvcp_probe.hpp"
#include "ugvwatch/camera/mono8_converter.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::camera {

namespace {

constexpr std::string_view kAravisName = "aravis";
constexpr int kStreamBuffers = 8;
constexpr std::chrono::milliseconds kProbeTimeout{300};
constexpr std::chrono::seconds kExposureRefresh{1};

std::string describe(const std::string& id) {
  return id.empty() ? std::string("any camera") : "'" + id + "'";
}

// Takes the message of a GError and frees it.
std::string take_message(GError*& error) {
  // The message may quote what the camera answered: escaped (docs/reliability.md, "Logs").
  std::string message =
      error != nullptr && error->message != nullptr ? escape_bytes(error->message, 256) : "unknown error";
  g_clear_error(&error);
  return message;
}

// GenICam PixelFormat entries for each configured format, the SFNC name first, then older names.
std::vector<const char*> genicam_names(PixelFormat format) {
  switch (format) {
    case PixelFormat::mono8:
      return {"Mono8"};
    case PixelFormat::mono16:
      return {"Mono16"};
    case PixelFormat::rgb8:
      return {"RGB8", "RGB8Packed"};
    case PixelFormat::bgr8:
      return {"BGR8", "BGR8Packed"};
    case PixelFormat::yuyv:
      return {"YUV422_8", "YUV422_YUYV_Packed"};
    case PixelFormat::bayer_rggb8:
      return {"BayerRG8"};
    case PixelFormat::bayer_grbg8:
      return {"BayerGR8"};
    case PixelFormat::bayer_gbrg8:
      return {"BayerGB8"};
    case PixelFormat::bayer_bggr8:
      return {"BayerBG8"};
  }
  return {};
}

std::optional<SourceFormat> source_format(ArvPixelFormat format) {
  switch (format) {
    case ARV_PIXEL_FORMAT_MONO_8:
      return SourceFormat::mono8;
    case ARV_PIXEL_FORMAT_MONO_16:
      return SourceFormat::mono16_le;
    case ARV_PIXEL_FORMAT_BAYER_RG_8:
      return SourceFormat::bayer_rggb8;
    case ARV_PIXEL_FORMAT_BAYER_GR_8:
      return SourceFormat::bayer_grbg8;
    case ARV_PIXEL_FORMAT_BAYER_GB_8:
      return SourceFormat::bayer_gbrg8;
    case ARV_PIXEL_FORMAT_BAYER_BG_8:
      return SourceFormat::bayer_bggr8;
    case ARV_PIXEL_FORMAT_RGB_8_PACKED:
      return SourceFormat::rgb8;
    case ARV_PIXEL_FORMAT_BGR_8_PACKED:
      return SourceFormat::bgr8;
    case ARV_PIXEL_FORMAT_YUV_422_YUYV_PACKED:
      return SourceFormat::yuyv;
    case ARV_PIXEL_FORMAT_YUV_422_PACKED:
      return SourceFormat::uyvy;
    default:
      return std::nullopt;
  }
}

std::string_view buffer_status_text(ArvBufferStatus status) {
  switch (status) {
    case ARV_BUFFER_STATUS_SUCCESS:
      return "complete";
    case ARV_BUFFER_STATUS_CLEARED:
      return "cleared";
    case ARV_BUFFER_STATUS_TIMEOUT:
      return "timed out before all packets arrived";
    case ARV_BUFFER_STATUS_MISSING_PACKETS:
      return "missing packets";
    case ARV_BUFFER_STATUS_WRONG_PACKET_ID:
      return "wrong packet id";
    case ARV_BUFFER_STATUS_SIZE_MISMATCH:
      return "larger than the buffer";
    case ARV_BUFFER_STATUS_FILLING:
      return "still filling";
    case ARV_BUFFER_STATUS_ABORTED:
      return "aborted";
    default:
      return "unknown status";
  }
}

// Whether the camera was lost, and whether Aravis' heartbeat thread has said so. The heartbeat
// emits "control-lost" at most once per device, about 5 to 8 s after the camera stopped answering,
// and holds a reference to the device while it does: were ours dropped during the emission, the
// device would be finalised on the heartbeat thread, which would then join itself (GLib aborts the
// process). So the releaser keeps a released camera's device until the emission is over or can no
// longer come (docs/cameras.md). Shared with the signal handler, which the device releases when it
// is finalised.
class ControlLoss {
 public:
  // On the heartbeat thread, inside the emission.
  void signal() {
    lost_.store(true);
    {
      std::lock_guard lock(mutex_);
      signalled_ = true;
    }
    signalled_cv_.notify_all();
  }
  // Our own verdict (no frame for too long), before the heartbeat's.
  void abandon() { lost_.store(true); }
  [[nodiscard]] bool lost() const { return lost_.load(); }

  // Whether the heartbeat signalled by `deadline`.
  bool wait_signalled_until(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    return signalled_cv_.wait_until(lock, deadline, [this] { return signalled_; });
  }

 private:
  std::atomic<bool> lost_{false};
  std::mutex mutex_;
  std::condition_variable signalled_cv_;
  bool signalled_ = false;
};
using LostFlag = std::shared_ptr<ControlLoss>;

void on_control_lost(ArvDevice* /*device*/, gpointer data) { (*static_cast<LostFlag*>(data))->signal(); }
void release_lost_flag(gpointer data, GClosure* /*closure*/) { delete static_cast<LostFlag*>(data); }

// What the exposure monitor of an open camera shares with it: the monitor may still be inside a
// read when the camera is closed after it stopped answering, so it owns its state.
struct ExposureState {
  ExposureState(ArvCamera* c, double f, LostFlag l) : camera(c), fps(f), lost(std::move(l)) {}
  ArvCamera* camera;  // owned by the open camera, released only after the monitor is joined
  double fps;
  LostFlag lost;
  std::atomic<std::int64_t> exposure_ns{0};  // written by the monitor, read by the grab path
  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
};

// The exposure from ExposureTime; a camera without it is assumed to expose for half a frame
// period. Called where the open camera is constructed, then on its monitor only: the camera's
// features are never read from two threads at once (the grab path uses only the stream).
void read_exposure(ExposureState& state) {
  GError* error = nullptr;
  const gboolean available = arv_camera_is_exposure_time_available(state.camera, &error);
  if (error == nullptr && available) {
    const double us = arv_camera_get_exposure_time(state.camera, &error);
    if (error == nullptr && std::isfinite(us) && us >= 0.0) {
      state.exposure_ns.store(static_cast<std::int64_t>(us * 1000.0), std::memory_order_relaxed);
      return;
    }
  }
  g_clear_error(&error);
  state.exposure_ns.store(static_cast<std::int64_t>(0.5e9 / std::max(state.fps, 1.0)), std::memory_order_relaxed);
}

void monitor_exposure(const std::shared_ptr<ExposureState>& state) {
  std::unique_lock lock(state->mutex);
  for (;;) {
    if (state->wake.wait_for(lock, kExposureRefresh, [&] { return state->stopping; })) return;
    // A camera that stopped answering is not asked again: each read would be seconds of retries.
    if (state->lost->lost()) continue;
    lock.unlock();
    read_exposure(*state);
    lock.lock();
  }
}

// Releases cameras that stopped answering. Releasing one costs Aravis 5 to 10 s of GVCP retries
// (docs/cameras.md), which must not keep the driver from looking for the camera again, so it
// happens here, on one thread that the backend owns. Its destructor waits for the releases still
// queued, so that no thread of ours (nor Aravis' stream and heartbeat threads, which a release
// ends) outlives the backend (docs/reliability.md, "Threads and global state").
class Releaser {
 public:
  Releaser() = default;
  ~Releaser() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  Releaser(const Releaser&) = delete;
  Releaser& operator=(const Releaser&) = delete;

  // The monitor is joined before the camera goes: it may still be reading from it.
  void release(ArvCamera* camera, ArvStream* stream, std::thread monitor, LostFlag loss) {
    // Our own reference to the device, dropped only once the heartbeat cannot be emitting.
    auto* device = ARV_DEVICE(g_object_ref(arv_camera_get_device(camera)));
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back({camera, stream, device, std::move(monitor), std::move(loss),
                       std::chrono::steady_clock::now() + kHeartbeatGivesUp});
    }
    // Started with the first release: a camera that never dies costs no thread.
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
    wake_.notify_one();
  }

 private:
  // Aravis' heartbeat retries a silent camera for 5 s of 2.5 s GVCP reads, once a second: after
  // this long from the release (itself at least 2 s after the last frame) it has signalled, or the
  // camera answers again and it never will.
  static constexpr auto kHeartbeatGivesUp = std::chrono::seconds(9);
  // From the handler's return to the end of the emission is a few calls inside GLib.
  static constexpr auto kEmissionEnds = std::chrono::milliseconds(500);

  struct Job {
    ArvCamera* camera;
    ArvStream* stream;
    ArvDevice* device;
    std::thread monitor;
    LostFlag loss;
    std::chrono::steady_clock::time_point heartbeat_done;
  };

  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      // Stopping still drains the queue: every camera handed over is released.
      if (jobs_.empty()) return;
      Job job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      if (job.monitor.joinable()) job.monitor.join();
      g_object_unref(job.stream);
      g_object_unref(job.camera);
      if (job.loss->wait_signalled_until(job.heartbeat_done)) std::this_thread::sleep_for(kEmissionEnds);
      g_object_unref(job.device);  // the last reference: finalised here, where the heartbeat is joined
      lock.lock();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::thread thread_;  // started and joined on the driver's side only, never on itself
};

// Applies the settings feature by feature. A feature the camera lacks, or a value outside its
// range, is a warning: the camera still streams with what it has.
class Configurator {
 public:
  Configurator(ArvCamera* camera, const CameraOptions& settings, std::string label)
      : camera_(camera), settings_(settings), label_(std::move(label)) {}

  void apply() {
    pixel_format();
    region();
    frame_rate();
    exposure();
    gain();
  }

 private:
  void warn(std::string_view what) { spdlog::warn("aravis: camera {}: {}", label_, what); }
  bool failed(GError*& error, std::string_view what) {
    if (error == nullptr) return false;
    warn(fmt::format("{}: {}", what, take_message(error)));
    return true;
  }

  void pixel_format() {
    GError* error = nullptr;
    for (const char* name : genicam_names(settings_.pixel_format)) {
      const gboolean available =
          arv_camera_is_enumeration_entry_available(camera_, "PixelFormat", name, &error);
      if (failed(error, "cannot list PixelFormat")) return;
      if (!available) continue;
      arv_camera_set_pixel_format_from_string(camera_, name, &error);
      if (!failed(error, fmt::format("cannot set PixelFormat {}", name))) return;
    }
    const char* current = arv_camera_get_pixel_format_as_string(camera_, &error);
    const std::string current_name = current != nullptr ? escape_bytes(current) : take_message(error);
    warn(fmt::format("pixel format {} not offered; keeping {}", pixel_format_name(settings_.pixel_format),
                     current_name));
  }

  void region() {
    GError* error = nullptr;
    gint min_w = 0, max_w = 0, min_h = 0, max_h = 0;
    arv_camera_get_width_bounds(camera_, &min_w, &max_w, &error);
    if (failed(error, "cannot read the width range")) return;
    arv_camera_get_height_bounds(camera_, &min_h, &max_h, &error);
    if (failed(error, "cannot read the height range")) return;
    const int width = std::clamp(settings_.width, min_w, std::max(min_w, max_w));
    const int height = std::clamp(settings_.height, min_h, std::max(min_h, max_h));
    if (width != settings_.width || height != settings_.height) {
      warn(fmt::format("{}x{} is outside the camera's {}..{} x {}..{}; using {}x{}", settings_.width,
                       settings_.height, min_w, max_w, min_h, max_h, width, height));
    }
    arv_camera_set_region(camera_, 0, 0, width, height, &error);
    failed(error, fmt::format("cannot set the region to {}x{}", width, height));
  }

  void frame_rate() {
    GError* error = nullptr;
    const gboolean available = arv_camera_is_frame_rate_available(camera_, &error);
    if (failed(error, "cannot query the frame rate") || !available) {
      if (!available)
        warn(fmt::format("no frame rate control; it runs at its own rate, not {} fps", settings_.fps));
      return;
    }
    double low = 0.0, high = 0.0;
    arv_camera_get_frame_rate_bounds(camera_, &low, &high, &error);
    if (failed(error, "cannot read the frame rate range")) return;
    const double fps = std::clamp(settings_.fps, low, std::max(low, high));
    if (fps != settings_.fps)
      warn(fmt::format("{} fps is outside {}..{}; using {}", settings_.fps, low, high, fps));
    arv_camera_set_frame_rate(camera_, fps, &error);
    failed(error, fmt::format("cannot set the frame rate to {}", fps));
  }

  void exposure() {
    GError* error = nullptr;
    const gboolean has_auto = arv_camera_is_exposure_auto_available(camera_, &error);
    if (failed(error, "cannot query ExposureAuto")) return;
    if (!settings_.exposure_us) {
      if (has_auto) {
        arv_camera_set_exposure_time_auto(camera_, ARV_AUTO_CONTINUOUS, &error);
        failed(error, "cannot switch on automatic exposure");
      } else {
        warn("no automatic exposure; the exposure stays as the camera has it");
      }
      return;
    }
    if (has_auto) {
      arv_camera_set_exposure_time_auto(camera_, ARV_AUTO_OFF, &error);
      if (failed(error, "cannot switch off automatic exposure")) return;
    }
    const gboolean has_time = arv_camera_is_exposure_time_available(camera_, &error);
    if (failed(error, "cannot query ExposureTime") || !has_time) {
      if (!has_time)
        warn(fmt::format("no exposure control; exposure_us = {} is not applied", *settings_.exposure_us));
      return;
    }
    double low = 0.0, high = 0.0;
    arv_camera_get_exposure_time_bounds(camera_, &low, &high, &error);
    if (failed(error, "cannot read the exposure range")) return;
    const double us = std::clamp(*settings_.exposure_us, low, std::max(low, high));
    if (us != *settings_.exposure_us) {
      warn(fmt::format("exposure {} us is outside {}..{} us; using {}", *settings_.exposure_us, low, high,
                       us));
    }
    arv_camera_set_exposure_time(camera_, us, &error);
    failed(error, fmt::format("cannot set the exposure to {} us", us));
  }

  void gain() {
    GError* error = nullptr;
    const gboolean has_auto = arv_camera_is_gain_auto_available(camera_, &error);
    if (failed(error, "cannot query GainAuto")) return;
    if (!settings_.gain_db) {
      if (has_auto) {
        arv_camera_set_gain_auto(camera_, ARV_AUTO_CONTINUOUS, &error);
        failed(error, "cannot switch on automatic gain");
      } else {
        warn("no automatic gain; the gain stays as the camera has it");
      }
      return;
    }
    if (has_auto) {
      arv_camera_set_gain_auto(camera_, ARV_AUTO_OFF, &error);
      if (failed(error, "cannot switch off automatic gain")) return;
    }
    const gboolean has_gain = arv_camera_is_gain_available(camera_, &error);
    if (failed(error, "cannot query Gain") || !has_gain) {
      if (!has_gain) warn(fmt::format("no gain control; gain_db = {} is not applied", *settings_.gain_db));
      return;
    }
    double low = 0.0, high = 0.0;
    arv_camera_get_gain_bounds(camera_, &low, &high, &error);
    if (failed(error, "cannot read the gain range")) return;
    const double db = std::clamp(*settings_.gain_db, low, std::max(low, high));
    if (db != *settings_.gain_db)
      warn(fmt::format("gain {} dB is outside {}..{} dB; using {}", *settings_.gain_db, low, high, db));
    arv_camera_set_gain(camera_, db, &error);
    failed(error, fmt::format("cannot set the gain to {} dB", db));
  }

  ArvCamera* camera_;
  const CameraOptions& settings_;
  std::string label_;
};

class AravisOpenCamera final : public OpenCamera {
 public:
  AravisOpenCamera(ArvCamera* camera, ArvStream* stream, LostFlag lost, std::string label, bool gige,
                   double fps, bool auto_exposure, std::shared_ptr<Releaser> releaser)
      : camera_(camera),
        stream_(stream),
        lost_(std::move(lost)),
        label_(std::move(label)),
        // About one second of frames: long enough to find a low-delay arrival, short enough to
        // follow the drift of the camera's clock.
        arrival_offset_(static_cast<std::size_t>(std::clamp(fps, 16.0, 256.0))),
        // GigE Vision 1.x block ids are 16 bits and skip 0; USB3 Vision ids are 64 bits.
        gaps_(gige ? 65536 : 0, 1),
        releaser_(std::move(releaser)),
        exposure_(std::make_shared<ExposureState>(camera, fps, lost_)) {
    read_exposure(*exposure_);
    // Under auto exposure the exposure is read again once a second. That read is a GVCP
    // transaction, which a camera that stopped answering makes last seconds of retries: on the
    // grab path it would hold up the frames already received and the driver's notice of the loss,
    // so it has a thread of its own, owned and joined by the camera (docs/cameras.md).
    if (auto_exposure) monitor_ = std::thread([state = exposure_] { monitor_exposure(state); });
  }

  ~AravisOpenCamera() override {
    {
      std::lock_guard lock(exposure_->mutex);
      exposure_->stopping = true;
    }
    exposure_->wake.notify_all();
    if (lost_->lost()) {
      // The monitor may be inside a read the dead camera never answers, and releasing the camera
      // blocks on GVCP retries for 5 to 10 s (the stream and the control channel are each closed
      // with register writes): both are left to the backend's releaser, which joins the monitor
      // before the camera goes, so that the driver can look for the camera again (and stop) at once.
      releaser_->release(camera_, stream_, std::move(monitor_), lost_);
      return;
    }
    // A camera that answers: the monitor ends within one read.
    if (monitor_.joinable()) monitor_.join();
    GError* error = nullptr;
    arv_camera_stop_acquisition(camera_, &error);
    if (error != nullptr) spdlog::debug("aravis: camera {}: stopping: {}", label_, take_message(error));
    g_object_unref(stream_);
    g_object_unref(camera_);
  }

  void abandon() override { lost_->abandon(); }

  GrabResult grab(std::chrono::milliseconds timeout, Frame& frame) override {
    GrabResult result;
    if (lost_->lost()) {
      result.kind = GrabResult::Kind::lost;
      result.reason = fmt::format("aravis: control of camera {} lost (it stopped answering)", label_);
      return result;
    }
    const auto timeout_us = static_cast<guint64>(std::chrono::microseconds(timeout).count());
    ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream_, timeout_us);
    if (buffer == nullptr) return result;  // timeout
    const std::int64_t received_ns = realtime_ns();
    result.dropped = gaps_.lost_before(arv_buffer_get_frame_id(buffer));

    const ArvBufferStatus status = arv_buffer_get_status(buffer);
    if (status != ARV_BUFFER_STATUS_SUCCESS) {
      ++result.dropped;  // an incomplete transfer is a frame lost in transport
      spdlog::debug("aravis: camera {}: frame {} {}", label_, arv_buffer_get_frame_id(buffer),
                    buffer_status_text(status));
      arv_stream_push_buffer(stream_, buffer);
      return result;
    }
    convert(buffer, received_ns, frame, result);
    arv_stream_push_buffer(stream_, buffer);
    return result;
  }

 private:
  void convert(ArvBuffer* buffer, std::int64_t received_ns, Frame& frame, GrabResult& result) {
    const ArvPixelFormat pixel_format = arv_buffer_get_image_pixel_format(buffer);
    const auto format = source_format(pixel_format);
    if (!format) {
      result.kind = GrabResult::Kind::bad_frame;
      result.reason =
          fmt::format("aravis: camera {} sends pixel format 0x{:08x}, which has no mono8 conversion", label_,
                      static_cast<std::uint32_t>(pixel_format));
      return;
    }
    size_t size = 0;
    const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_image_data(buffer, &size));
    gint x_padding = 0, y_padding = 0;
    arv_buffer_get_image_padding(buffer, &x_padding, &y_padding);
    SourceImage image;
    image.format = *format;
    image.width = arv_buffer_get_image_width(buffer);
    image.height = arv_buffer_get_image_height(buffer);
    image.stride = static_cast<std::size_t>(image.width) * bytes_per_pixel(*format).value_or(1) +
                   static_cast<std::size_t>(std::max(x_padding, 0));
    image.bytes = {data, data == nullptr ? 0 : size};
    if (auto converted = converter_.convert(image, frame); !converted) {
      result.kind = GrabResult::Kind::bad_frame;
      result.reason = fmt::format("aravis: camera {}: {}", label_, converted.error_text());
      return;
    }
    frame.received_ns = received_ns;
    frame.host_ns = exposure_middle(buffer);
    result.kind = GrabResult::Kind::frame;
  }

  // The system stamp is the host time at which the frame's first packet (the leader) arrived,
  // shortly after the end of the exposure; the device stamp is jitter-free but in the camera's
  // clock. The device stamp moved onto the host clock by the least-delayed leader of the last
  // second gives the end of the exposure without the network's jitter.
  std::int64_t exposure_middle(ArvBuffer* buffer) {
    const std::int64_t exposure_ns = exposure_->exposure_ns.load(std::memory_order_relaxed);
    const auto system_ns = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
    const auto device_ns = static_cast<std::int64_t>(arv_buffer_get_timestamp(buffer));
    // Aravis copies the system stamp into the device stamp when the camera has no clock.
    if (device_ns == 0 || device_ns == system_ns) return system_ns - exposure_ns / 2;
    return arrival_offset_.map(device_ns + exposure_ns, system_ns) - exposure_ns / 2;
  }

  ArvCamera* camera_;
  ArvStream* stream_;
  LostFlag lost_;
  std::string label_;
  ArrivalOffsetFilter arrival_offset_;
  FrameCounterGaps gaps_;
  Mono8Converter converter_;
  std::shared_ptr<Releaser> releaser_;
  std::shared_ptr<ExposureState> exposure_;
  std::thread monitor_;  // under auto exposure only
};

class AravisBackend final : public CameraBackend {
 public:
  explicit AravisBackend(CameraOptions settings) : settings_(std::move(settings)) {}

  [[nodiscard]] std::string_view name() const override { return kAravisName; }

  Result<std::unique_ptr<OpenCamera>> open(const std::atomic<bool>& stop_requested) override {
    const std::string& id = settings_.id;
    const std::string not_found =
        id.empty() ? std::string("aravis: no camera found") : fmt::format("aravis: no camera '{}' found", id);
    if (is_ipv4_address(id)) {
      if (auto probed = probe_gvcp(id, kProbeTimeout, stop_requested); !probed)
        return error_message(not_found + ": " + probed.error_text());
    }
    GError* error = nullptr;
    ArvCamera* camera = arv_camera_new(id.empty() ? nullptr : id.c_str(), &error);
    if (camera == nullptr) return error_message(not_found + ": " + take_message(error));

    const char* device_id = arv_camera_get_device_id(camera, nullptr);
    const std::string label =
        id.empty() ? quote_bytes(device_id != nullptr ? device_id : "?") : describe(id);
    Configurator(camera, settings_, label).apply();

    double fps = settings_.fps;
    if (arv_camera_is_frame_rate_available(camera, nullptr)) {
      const double actual = arv_camera_get_frame_rate(camera, &error);
      if (error == nullptr && actual > 0.0) fps = actual;
      g_clear_error(&error);
    }

    const guint payload = arv_camera_get_payload(camera, &error);
    if (error != nullptr || payload == 0) {
      const std::string why = error != nullptr ? take_message(error) : std::string("payload size 0");
      g_object_unref(camera);
      return error_message(fmt::format("aravis: camera {}: cannot size the frame buffers: {}", label, why));
    }
    ArvStream* stream = arv_camera_create_stream(camera, nullptr, nullptr, &error);
    if (stream == nullptr) {
      const std::string why = take_message(error);
      g_object_unref(camera);
      return error_message(fmt::format("aravis: camera {}: cannot create the stream: {}", label, why));
    }
    if (ARV_IS_GV_STREAM(stream)) {
      // Room in the socket for a whole frame: a burst of packets must not overflow the default.
      g_object_set(stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
    }
    for (int i = 0; i < kStreamBuffers; ++i) arv_stream_push_buffer(stream, arv_buffer_new_allocate(payload));

    auto lost = std::make_shared<ControlLoss>();
    g_signal_connect_data(arv_camera_get_device(camera), "control-lost", G_CALLBACK(on_control_lost),
                          new LostFlag(lost), release_lost_flag, GConnectFlags{});

    arv_camera_start_acquisition(camera, &error);
    if (error != nullptr) {
      const std::string why = take_message(error);
      g_object_unref(stream);
      g_object_unref(camera);
      return error_message(fmt::format("aravis: camera {}: cannot start the acquisition: {}", label, why));
    }
    spdlog::info("aravis: camera {} streaming, {:.1f} fps, {} byte frames", label, fps, payload);
    return std::unique_ptr<OpenCamera>(std::make_unique<AravisOpenCamera>(
        camera, stream, std::move(lost), label, arv_camera_is_gv_device(camera) != FALSE, fps,
        !settings_.exposure_us.has_value(), releaser_));
  }

 private:
  CameraOptions settings_;
  // Shared with the open cameras, which hand it what they cannot release at once; the last owner
  // to go (normally the backend, after the driver thread has closed its camera) joins it.
  std::shared_ptr<Releaser> releaser_ = std::make_shared<Releaser>();
};

}  // namespace

std::unique_ptr<CameraBackend> make_aravis_backend(const CameraOptions& settings) {
  return std::make_unique<AravisBackend>(settings);
}

}  // namespace ugvwatch::camera
