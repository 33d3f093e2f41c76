#include "odometry_input.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/result.hpp"

namespace ugvwatch::daemon {

namespace {

// Bounds of a ground vehicle: anything beyond is a broken sender, not a fast robot.
constexpr double kMaxSpeedMps = 30.0;
constexpr double kMaxYawRateRps = 10.0;

Result<double> bounded_number(const nlohmann::json& object, const char* key, double bound) {
  const auto it = object.find(key);
  if (it == object.end()) return error_message(std::string("\"") + key + "\" is missing");
  if (!it->is_number()) return error_message(std::string("\"") + key + "\" is not a number");
  const double value = it->get<double>();
  if (!std::isfinite(value) || std::abs(value) > bound) {
    return error_message(std::string("\"") + key + "\" is outside [-" + std::to_string(bound) + ", " +
                         std::to_string(bound) + "]");
  }
  return value;
}

}  // namespace

Result<OdometrySample> parse_odometry(std::string_view datagram) {
  const auto root = nlohmann::json::parse(datagram.begin(), datagram.end(), nullptr, false);
  if (root.is_discarded() || !root.is_object()) return error_message("not a JSON object");
  const auto type = root.find("type");
  if (type == root.end() || !type->is_string() || type->get<std::string>() != "odometry") {
    return error_message("\"type\" is not \"odometry\"");
  }
  const auto v = bounded_number(root, "v", kMaxSpeedMps);
  if (!v) return v.errors();
  const auto w = bounded_number(root, "w", kMaxYawRateRps);
  if (!w) return w.errors();
  OdometrySample sample;
  sample.speed_mps = *v;
  sample.yaw_rate_rps = *w;
  return sample;
}

output::Result<std::unique_ptr<OdometryInput>> OdometryInput::open(const std::string& address) {
  auto bind = output::parse_bind_address(address);
  if (!bind) return output::Error{"tracking.odometry: " + bind.error().message};
  output::ReceiverOptions options;
  options.bind = bind.value();
  auto receiver = output::DatagramReceiver::open(options);
  if (!receiver) return output::Error{"tracking.odometry: " + address + ": " + receiver.error().message};
  return std::unique_ptr<OdometryInput>(new OdometryInput(std::move(receiver).value()));
}

OdometryInput::OdometryInput(std::unique_ptr<output::DatagramReceiver> receiver)
    : receiver_(std::move(receiver)), thread_([this] { run(); }) {}

OdometryInput::~OdometryInput() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

void OdometryInput::run() {
  // The thread's boundary (docs/reliability.md): a datagram whose handling throws is ignored like
  // a malformed one, and the thread goes on.
  while (!stopping_) {
    try {
      receive_one();
    } catch (const std::exception& e) {
      if (rejected_++ % 100 == 0) spdlog::warn("odometry: a datagram ignored: {}", e.what());
    }
  }
}

void OdometryInput::receive_one() {
  auto got = receiver_->receive(std::chrono::milliseconds(100));
  if (!got) {
    spdlog::warn("odometry: {}", got.error().message);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return;
  }
  if (!got.value()) return;
  auto parsed = parse_odometry(got.value()->bytes);
  if (!parsed) {
    if (rejected_++ % 100 == 0) {
      spdlog::warn("odometry: a datagram from {} ignored: {} ({} so far)", got.value()->source.to_string(),
                   parsed.error_text(), rejected_.load());
    }
    return;
  }
  parsed->received_ns = realtime_ns();
  std::lock_guard lock(mutex_);
  latest_ = parsed.value();
  ++accepted_;
}

std::optional<OdometrySample> OdometryInput::latest(std::int64_t now_ns, std::int64_t max_age_ns) const {
  std::lock_guard lock(mutex_);
  if (!latest_ || now_ns - latest_->received_ns > max_age_ns) return std::nullopt;
  return latest_;
}

}  // namespace ugvwatch::daemon
