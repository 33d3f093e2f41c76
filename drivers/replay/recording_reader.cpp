#include "ugvwatch/replay/recording_reader.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "frame_payload.hpp"
#include "issue_log.hpp"
#include "recording_files.hpp"
#include "stream_reader.hpp"

namespace ugvwatch::replay {

namespace fs = std::filesystem;

namespace {

// A manifest is a few hundred bytes; anything far larger is not one, and is not read into memory.
constexpr std::uintmax_t kMaxManifestBytes = 1u << 20;

Result<Manifest> read_manifest(const fs::path& dir) {
  const fs::path path = dir / files::kManifest;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) {
    return Error{fmt::format("{}: missing; {} is not a ugvwatch recording (or its creation was interrupted)",
                             path.string(), dir.string())};
  }
  if (!fs::is_regular_file(status)) return Error{fmt::format("{}: not a regular file", path.string())};
  const auto size = fs::file_size(path, ec);
  if (ec) return Error{fmt::format("{}: cannot stat: {}", path.string(), ec.message()), ec.value()};
  if (size > kMaxManifestBytes) {
    return Error{fmt::format("{}: {} bytes is too large for a manifest (limit {})", path.string(), size,
                             kMaxManifestBytes)};
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) return Error{fmt::format("{}: cannot read", path.string())};
  return parse_manifest(text.str(), path.string());
}

}  // namespace

std::int64_t host_ns(const ReplayEvent& event) {
  if (const auto* laser = std::get_if<LaserEvent>(&event)) return laser->host_ns;
  return std::get<CameraFrame>(event).header.received_ns;
}

std::string_view to_string(ReadIssue::Kind kind) {
  switch (kind) {
    case ReadIssue::Kind::torn_tail:
      return "torn_tail";
    case ReadIssue::Kind::corrupt_data:
      return "corrupt_data";
    case ReadIssue::Kind::invalid_record:
      return "invalid_record";
    case ReadIssue::Kind::read_error:
      return "read_error";
  }
  return "unknown";
}

struct RecordingReader::Impl {
  Manifest manifest;
  IssueLog issues;
  std::unique_ptr<StreamReader> laser;
  std::unique_ptr<StreamReader> camera;
  std::optional<LaserEvent> laser_lookahead;
  std::optional<CameraFrame> camera_lookahead;

  // Fill the lookahead with the next well-formed record of the stream, if there is one.
  void peek_laser() {
    if (laser_lookahead || !laser) return;
    while (auto record = laser->next()) {
      const auto type = static_cast<LaserEventType>(record->type);
      if (!is_defined(type)) {
        laser->reject(*record,
                      fmt::format("record type 0x{:02x} is not defined for laser streams", record->type));
        continue;
      }
      laser_lookahead = LaserEvent{.type = type, .host_ns = record->host_ns, .bytes = record->payload};
      return;
    }
  }

  void peek_camera() {
    if (camera_lookahead || !camera) return;
    while (auto record = camera->next()) {
      if (record->type != kFrameRecordType) {
        camera->reject(*record,
                       fmt::format("record type 0x{:02x} is not defined for camera streams", record->type));
        continue;
      }
      if (record->payload.size() < kFramePayloadHeaderSize) {
        camera->reject(*record,
                       fmt::format("frame payload of {} bytes is shorter than the {}-byte frame header",
                                   record->payload.size(), kFramePayloadHeaderSize));
        continue;
      }
      const FrameHeader header = decode_frame_payload_header(record->payload, record->host_ns);
      const auto pixels = record->payload.subspan(kFramePayloadHeaderSize);
      if (auto checked = check_frame_header(header, pixels.size()); !checked) {
        camera->reject(*record, fmt::format("frame {}: {}", header.sequence, checked.error().message));
        continue;
      }
      camera_lookahead = CameraFrame{.header = header, .pixels = pixels};
      return;
    }
  }
};

Result<RecordingReader> RecordingReader::open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return Error{fmt::format("{}: not a directory; a recording is a directory holding {}", dir.string(),
                             files::kManifest)};
  }
  auto manifest = read_manifest(dir);
  if (!manifest.ok()) return manifest.error();

  auto impl = std::make_unique<Impl>();
  impl->manifest = std::move(manifest).value();
  const auto open_stream = [&](const char* name, StreamKind kind,
                               std::unique_ptr<StreamReader>& out) -> std::optional<Error> {
    const fs::path path = dir / name;
    if (!fs::exists(path, ec)) return std::nullopt;  // that stream was not recorded
    auto stream = StreamReader::open(path, kind, impl->issues);
    if (!stream.ok()) return stream.error();
    out = std::move(stream).value();
    return std::nullopt;
  };
  if (auto error = open_stream(files::kLaserStream, StreamKind::laser, impl->laser)) return *error;
  if (auto error = open_stream(files::kCameraStream, StreamKind::camera, impl->camera)) return *error;
  if (!impl->laser && !impl->camera) {
    return Error{fmt::format("{}: holds neither {} nor {}; nothing to replay", dir.string(),
                             files::kLaserStream, files::kCameraStream)};
  }
  return RecordingReader(std::move(impl));
}

RecordingReader::RecordingReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RecordingReader::RecordingReader(RecordingReader&&) noexcept = default;
RecordingReader& RecordingReader::operator=(RecordingReader&&) noexcept = default;
RecordingReader::~RecordingReader() = default;

const Manifest& RecordingReader::manifest() const {
  return impl_->manifest;
}
bool RecordingReader::has_laser() const {
  return impl_->laser != nullptr;
}
bool RecordingReader::has_camera() const {
  return impl_->camera != nullptr;
}

std::optional<LaserEvent> RecordingReader::next_laser() {
  impl_->peek_laser();
  return std::exchange(impl_->laser_lookahead, std::nullopt);
}

std::optional<CameraFrame> RecordingReader::next_frame() {
  impl_->peek_camera();
  return std::exchange(impl_->camera_lookahead, std::nullopt);
}

std::optional<ReplayEvent> RecordingReader::next_event() {
  impl_->peek_laser();
  impl_->peek_camera();
  auto& laser = impl_->laser_lookahead;
  auto& camera = impl_->camera_lookahead;
  if (laser && (!camera || laser->host_ns <= camera->header.received_ns)) {
    return ReplayEvent(*std::exchange(laser, std::nullopt));
  }
  if (camera) return ReplayEvent(*std::exchange(camera, std::nullopt));
  return std::nullopt;
}

const std::vector<ReadIssue>& RecordingReader::issues() const {
  return impl_->issues.all();
}
std::uint64_t RecordingReader::laser_records_read() const {
  return impl_->laser ? impl_->laser->records_read() : 0;
}
std::uint64_t RecordingReader::camera_records_read() const {
  return impl_->camera ? impl_->camera->records_read() : 0;
}

}  // namespace ugvwatch::replay
