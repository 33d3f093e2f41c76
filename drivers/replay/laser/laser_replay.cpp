#include "ugvwatch/replay/laser_replay.hpp"

#include <deque>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::replay {

namespace {
// Recorded times feed the device clock estimation, whose arithmetic assumes real CLOCK_REALTIME
// readings; 0 (1970) to 2^62 ns (2116) leaves it the headroom of their sums and differences.
constexpr std::int64_t kLatestPlausibleNs = std::int64_t{1} << 62;
bool plausible_time(std::int64_t ns) { return ns >= 0 && ns <= kLatestPlausibleNs; }
}  // namespace

struct LaserReplay::State {
  explicit State(RecordingReader r)
      : reader(std::move(r)),
        stream([this](const Scan& s) { pending.push_back(s); },
               [](std::string_view message) { spdlog::debug("replay laser: {}", message); }) {}

  RecordingReader reader;
  hokuyo::ScanStream stream;
  // One received record may complete several scans (the live socket read them in one go): each is
  // returned in turn.
  std::deque<Scan> pending;
  Scan latest;
  std::int64_t offset_ns = 0;
};

void LaserReplay::set_time_offset(std::int64_t offset_ns) { state_->offset_ns = offset_ns; }

Result<LaserReplay> LaserReplay::open(const std::filesystem::path& dir) {
  auto reader = RecordingReader::open(dir);
  if (!reader) return reader.error();
  if (!reader->has_laser()) return Error{"recording " + dir.string() + " has no laser stream (laser.rec)", 0};
  return LaserReplay(std::move(reader.value()));
}

LaserReplay::LaserReplay(RecordingReader reader) : state_(std::make_unique<State>(std::move(reader))) {}
LaserReplay::LaserReplay(LaserReplay&&) noexcept = default;
LaserReplay& LaserReplay::operator=(LaserReplay&&) noexcept = default;
LaserReplay::~LaserReplay() = default;

const Scan* LaserReplay::next_scan() {
  auto& s = *state_;
  while (s.pending.empty()) {
    const auto event = s.reader.next_laser();
    if (!event) return nullptr;
    const std::span<const char> bytes(reinterpret_cast<const char*>(event->bytes.data()), event->bytes.size());
    const std::string_view text(bytes.data(), bytes.size());
    if (!plausible_time(event->host_ns) || !plausible_time(event->host_ns + s.offset_ns)) {
      spdlog::warn("replay laser: {} record stamped {} ns skipped: not a CLOCK_REALTIME time (0 to 2^62 ns)",
                   to_string(event->type), event->host_ns);
      continue;
    }
    const auto t = event->host_ns + s.offset_ns;
    switch (event->type) {
      case LaserEventType::connected: s.stream.on_connected(t, text); break;
      case LaserEventType::sent: s.stream.on_sent(t, bytes); break;
      case LaserEventType::received: s.stream.on_received(t, bytes); break;
      case LaserEventType::disconnected: s.stream.on_disconnected(t, text); break;
    }
  }
  s.latest = std::move(s.pending.front());
  s.pending.pop_front();
  return &s.latest;
}

std::uint64_t LaserReplay::run(double speed, const std::function<void(const Scan&)>& on_scan,
                               const std::function<bool()>& keep_going) {
  auto clock = ReplayClock::create(speed);
  if (!clock) return 0;
  std::uint64_t delivered = 0;
  while (keep_going()) {
    const Scan* scan = next_scan();
    if (scan == nullptr) break;
    // Pace on the time the scan arrived when it was recorded: that is when live delivered it.
    clock->wait_until_due(scan->received_ns);
    on_scan(*scan);
    ++delivered;
  }
  return delivered;
}

const hokuyo::ScanStreamCounters& LaserReplay::counters() const { return state_->stream.counters(); }
const RecordingReader& LaserReplay::reader() const { return state_->reader; }

}  // namespace ugvwatch::replay
