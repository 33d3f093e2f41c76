#include "ugvwatch/replay/recording_writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <system_error>
#include <utility>
#include <vector>

#include "frame_payload.hpp"
#include "recording_files.hpp"
#include "stream_writer.hpp"
#include "system_error_text.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/unique_fd.hpp"

namespace ugvwatch::replay {

namespace fs = std::filesystem;

namespace {

Status prepare_empty_directory(const fs::path& dir) {
  std::error_code ec;
  const auto status = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    return Error{fmt::format("{}: cannot inspect: {}", dir.string(), ec.message()), ec.value()};
  }
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) {
      return Error{fmt::format("{}: exists and is not a directory", dir.string())};
    }
    const fs::directory_iterator first(dir, ec);
    if (ec) return Error{fmt::format("{}: cannot list: {}", dir.string(), ec.message()), ec.value()};
    if (first != fs::directory_iterator()) {
      return Error{
          fmt::format("{}: refusing to record into a directory that is not empty (it holds \"{}\"); "
                      "choose a new directory",
                      dir.string(), first->path().filename().string())};
    }
    return {};
  }
  fs::create_directories(dir, ec);
  if (ec)
    return Error{fmt::format("{}: cannot create directory: {}", dir.string(), ec.message()), ec.value()};
  return {};
}

Status sync_path(const fs::path& path, int open_flags) {
  UniqueFd fd(::open(path.c_str(), open_flags | O_CLOEXEC));
  if (!fd.valid() || ::fsync(fd.get()) != 0) {
    const int err = errno;
    return Error{fmt::format("{}: cannot sync to disk: {}", path.string(), system_error_text(err)), err};
  }
  return {};
}

// Written to a temporary name, synced, then renamed: a reader sees no manifest or a complete one.
Status write_manifest_atomically(const fs::path& dir, const Manifest& manifest) {
  const fs::path final_path = dir / files::kManifest;
  const fs::path temporary_path = dir / (std::string(files::kManifest) + ".tmp");
  const std::string text = manifest_to_json(manifest);
  {
    UniqueFd fd(::open(temporary_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
    if (!fd.valid()) {
      const int err = errno;
      return Error{fmt::format("{}: cannot create: {}", temporary_path.string(), system_error_text(err)),
                   err};
    }
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd.get(), text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int err = n < 0 ? errno : EIO;
        ::unlink(temporary_path.c_str());
        return Error{fmt::format("{}: cannot write: {}", temporary_path.string(), system_error_text(err)),
                     err};
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd.get()) != 0 || fd.reset() != 0) {
      const int err = errno;
      ::unlink(temporary_path.c_str());
      return Error{fmt::format("{}: cannot sync: {}", temporary_path.string(), system_error_text(err)), err};
    }
  }
  if (::rename(temporary_path.c_str(), final_path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary_path.c_str());
    return Error{fmt::format("{}: cannot rename to {}: {}", temporary_path.string(), final_path.string(),
                             system_error_text(err)),
                 err};
  }
  return {};
}

}  // namespace

Result<RecordingWriter> RecordingWriter::create(const fs::path& dir, Manifest manifest,
                                                const RecordingOptions& options) {
  if (!options.laser && !options.camera) {
    return Error{fmt::format("{}: nothing to record: neither the laser nor the camera stream is enabled",
                             dir.string())};
  }
  if (options.sync_interval.count() < 0) {
    return Error{fmt::format("{}: sync interval must not be negative ({} ns given)", dir.string(),
                             options.sync_interval.count())};
  }
  if (manifest.node.empty()) {
    return Error{fmt::format("{}: the manifest needs a node name", dir.string())};
  }
  if (Status prepared = prepare_empty_directory(dir); !prepared.ok()) return prepared.error();

  manifest.format_version = kFormatVersion;
  if (manifest.created_ns == 0) manifest.created_ns = realtime_ns();

  std::vector<fs::path> created;
  const auto fail = [&created](const Error& error) -> Error {
    // Leaves the directory as it was found, so that retrying with the same directory works.
    for (const auto& path : created) ::unlink(path.c_str());
    return error;
  };

  std::unique_ptr<StreamWriter> laser;
  std::unique_ptr<StreamWriter> camera;
  if (options.laser) {
    auto stream = StreamWriter::create(dir / files::kLaserStream, StreamKind::laser, options.sync_interval);
    if (!stream.ok()) return fail(stream.error());
    created.push_back(dir / files::kLaserStream);
    laser = std::move(stream).value();
  }
  if (options.camera) {
    auto stream = StreamWriter::create(dir / files::kCameraStream, StreamKind::camera, options.sync_interval);
    if (!stream.ok()) return fail(stream.error());
    created.push_back(dir / files::kCameraStream);
    camera = std::move(stream).value();
  }
  if (Status written = write_manifest_atomically(dir, manifest); !written.ok()) return fail(written.error());
  created.push_back(dir / files::kManifest);
  if (Status synced = sync_path(dir, O_RDONLY | O_DIRECTORY); !synced.ok()) return fail(synced.error());

  return RecordingWriter(dir, std::move(manifest), std::move(laser), std::move(camera));
}

RecordingWriter::RecordingWriter(fs::path dir, Manifest manifest, std::unique_ptr<StreamWriter> laser,
                                 std::unique_ptr<StreamWriter> camera)
    : dir_(std::move(dir)),
      manifest_(std::move(manifest)),
      laser_(std::move(laser)),
      camera_(std::move(camera)) {}

RecordingWriter::RecordingWriter(RecordingWriter&&) noexcept = default;

RecordingWriter& RecordingWriter::operator=(RecordingWriter&& other) noexcept {
  if (this != &other) {
    if (Status closed = close(); !closed.ok()) spdlog::error("recording: {}", closed.error().message);
    dir_ = std::move(other.dir_);
    manifest_ = std::move(other.manifest_);
    laser_ = std::move(other.laser_);
    camera_ = std::move(other.camera_);
  }
  return *this;
}

RecordingWriter::~RecordingWriter() {
  if (Status closed = close(); !closed.ok()) spdlog::error("recording: {}", closed.error().message);
}

Status RecordingWriter::append_laser(LaserEventType type, std::int64_t host_ns,
                                     std::span<const std::byte> bytes) {
  if (!laser_) {
    return Error{
        fmt::format("{}: no laser stream in this recording (it was not enabled at creation)", dir_.string())};
  }
  if (!is_defined(type)) {
    return laser_->reject(fmt::format("unknown laser event type {}", static_cast<unsigned>(type)));
  }
  const std::array<std::span<const std::byte>, 1> parts{bytes};
  return laser_->append(static_cast<std::uint8_t>(type), host_ns, parts);
}

Status RecordingWriter::append_frame(const FrameHeader& header, std::span<const std::byte> pixels) {
  if (!camera_) {
    return Error{fmt::format("{}: no camera stream in this recording (it was not enabled at creation)",
                             dir_.string())};
  }
  if (auto checked = check_frame_header(header, pixels.size()); !checked) {
    return camera_->reject(fmt::format("frame {}: {}", header.sequence, checked.error().message));
  }
  const auto frame_header = encode_frame_payload_header(header);
  const std::array<std::span<const std::byte>, 2> parts{std::span<const std::byte>(frame_header), pixels};
  return camera_->append(kFrameRecordType, header.received_ns, parts);
}

Status RecordingWriter::flush() {
  Status result;
  if (laser_) result = laser_->sync();
  if (camera_) {
    Status synced = camera_->sync();
    if (result.ok()) result = std::move(synced);
  }
  return result;
}

Status RecordingWriter::close() {
  Status result;
  if (laser_) result = laser_->close();
  if (camera_) {
    Status closed = camera_->close();
    if (result.ok()) result = std::move(closed);
  }
  return result;
}

StreamCounters RecordingWriter::laser_counters() const {
  return laser_ ? laser_->counters() : StreamCounters{};
}
StreamCounters RecordingWriter::camera_counters() const {
  return camera_ ? camera_->counters() : StreamCounters{};
}

}  // namespace ugvwatch::replay
