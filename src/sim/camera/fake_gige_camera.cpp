#include "ugvwatch/sim/fake_gige_camera.hpp"

#include <arv.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <stdexcept>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::sim {

namespace {
constexpr const char* kSerial = "UGVSIM01";
}

struct FakeGigECamera::Impl {
  std::unique_ptr<SceneSimulator> scene;
  std::shared_ptr<const SceneFrameRenderer> renderer;
  std::int64_t epoch_realtime_ns = 0;
  std::int64_t scene_start_ns = 0;
  ArvGvFakeCamera* camera = nullptr;
  std::mutex render_mutex;  // the scene simulator is not thread-safe; Aravis may change threads
  std::atomic<std::uint64_t> rendered{0};
  std::atomic<std::uint64_t> skipped{0};
  cv::Mat image;

  ~Impl() {
    // Stops Aravis' threads before the scene and renderer they call into go away.
    if (camera != nullptr) g_object_unref(camera);
  }

  // Aravis fills a buffer per frame on its streaming thread, just before sending it.
  static void fill(ArvBuffer* buffer, void* data, guint32 /*exposure_us*/, guint32 /*gain*/,
                   ArvPixelFormat format) {
    static_cast<Impl*>(data)->render_into(buffer, format);
  }

  void render_into(ArvBuffer* buffer, ArvPixelFormat format) {
    const int width = arv_buffer_get_image_width(buffer);
    const int height = arv_buffer_get_image_height(buffer);
    // Aravis hands the buffer to this callback precisely to be written, but its accessor is const.
    // The buffer holds the camera's whole payload: Aravis checks that before calling (and skips
    // the frame otherwise); its reported size is only set after the callback, so it is not used.
    auto* pixels = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
    const cv::Size wanted = renderer->synthesizer().camera().image_size();
    if (format != ARV_PIXEL_FORMAT_MONO_8 || width != wanted.width || height != wanted.height || pixels == nullptr) {
      if (skipped++ % 100 == 0) {
        spdlog::warn("fake GigE camera: a {}x{} frame of pixel format 0x{:08x} cannot show the scene (it needs "
                     "{}x{} Mono8)",
                     width, height, static_cast<unsigned>(format), wanted.width, wanted.height);
      }
      return;
    }
    std::lock_guard lock(render_mutex);
    const auto scene_ns = scene_start_ns + std::max<std::int64_t>(0, realtime_ns() - epoch_realtime_ns);
    const auto frame = rendered++;
    renderer->render(scene->scan_at(scene_ns), frame, image);
    for (int row = 0; row < height; ++row) {
      std::memcpy(pixels + static_cast<std::size_t>(row) * static_cast<std::size_t>(width), image.ptr(row),
                  static_cast<std::size_t>(width));
    }
  }
};

FakeGigECamera::FakeGigECamera(const std::string& interface_address, std::unique_ptr<SceneSimulator> scene,
                               std::shared_ptr<const SceneFrameRenderer> renderer, std::int64_t epoch_realtime_ns,
                               std::int64_t scene_start_ns)
    : impl_(std::make_unique<Impl>()) {
  if (!scene || !renderer) throw std::invalid_argument("fake GigE camera: a scene and a renderer are needed");
  impl_->scene = std::move(scene);
  impl_->renderer = std::move(renderer);
  impl_->epoch_realtime_ns = epoch_realtime_ns;
  impl_->scene_start_ns = scene_start_ns;
  impl_->camera = arv_gv_fake_camera_new(interface_address.c_str(), kSerial);
  if (impl_->camera == nullptr || arv_gv_fake_camera_is_running(impl_->camera) == FALSE) {
    throw std::runtime_error("fake GigE camera: cannot serve on '" + interface_address +
                             "' (no such interface or address, or its GVCP port 3956 is taken)");
  }
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(impl_->camera), &Impl::fill, impl_.get());
}

FakeGigECamera::~FakeGigECamera() = default;

std::string FakeGigECamera::serial_number() const {
  return kSerial;
}

std::uint64_t FakeGigECamera::frames_rendered() const {
  return impl_->rendered.load();
}

std::uint64_t FakeGigECamera::frames_skipped() const {
  return impl_->skipped.load();
}

}  // namespace ugvwatch::sim
