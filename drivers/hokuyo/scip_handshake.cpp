#include "ugvwatch/hokuyo/scip_handshake.hpp"

#include <utility>

#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/hokuyo/scip_codec.hpp"

namespace ugvwatch::hokuyo {

ScipHandshake::ScipHandshake(StreamRequest request, StepRange steps, std::string tag)
    : request_(request), steps_(steps), tag_(std::move(tag)) {}

Status ScipHandshake::resolve_steps(const SensorParameters& sensor) {
  const int first = steps_.first.value_or(sensor.first_step);
  const int last = steps_.last.value_or(sensor.last_step);
  if (first < sensor.first_step || last > sensor.last_step || first > last) {
    // What matters first: a heartbeat carries the first 120 bytes of it.
    return error_message("steps " + std::to_string(first) + ".." + std::to_string(last) +
                         " requested, outside the sensor's PP (AMIN " + std::to_string(sensor.first_step) +
                         ", AMAX " + std::to_string(sensor.last_step) + ", " + escape_bytes(sensor.model) +
                         "): set first_step/last_step within it, or leave them unset");
  }
  request_.start_step = first;
  request_.end_step = last;
  return {};
}

std::string ScipHandshake::command_for(Stage stage) const {
  switch (stage) {
    case Stage::scip2: return "SCIP2.0\n";  // a SCIP 1.1 sensor would not understand a tag
    case Stage::quit: return command_with_tag("QT", tag_);
    case Stage::version: return command_with_tag("VV", tag_);
    case Stage::parameters: return command_with_tag("PP", tag_);
    case Stage::state: return command_with_tag("II", tag_);
    case Stage::tm_enter: return command_with_tag("TM0", tag_);
    case Stage::tm_sample: return command_with_tag("TM1", tag_);
    case Stage::tm_leave: return command_with_tag("TM2", tag_);
    case Stage::laser_on: return command_with_tag("BM", tag_);
    case Stage::stream: return stream_command(request_, tag_);
    case Stage::streaming: break;
  }
  return {};
}

std::string ScipHandshake::issue(Stage stage) {
  stage_ = stage;
  auto command = command_for(stage);
  pending_ = command.substr(0, command.size() - 1);
  return command;
}

std::string ScipHandshake::start() {
  samples_taken_ = 0;
  return issue(Stage::scip2);
}

std::string ScipHandshake::stop_command() const { return command_with_tag("QT", tag_); }

ScipHandshake::Step ScipHandshake::on_reply(const ScipResponse& reply) {
  Step step;
  if (stage_ == Stage::streaming || reply.echo != pending_) return step;
  // The status is the sensor's bytes: quoted only escaped (docs/reliability.md, "Logs").
  const auto& status = reply.status;
  const auto shown = quote_bytes(status);
  const auto refuse = [&](const char* what) {
    step.failure = std::string(what) + " refused with status " + shown + " (" +
                   std::string(status_meaning(reply.command(), status)) + ")";
    return step;
  };
  switch (stage_) {
    case Stage::scip2:
      // "0", "00" or "0E" (already in SCIP 2.0): the sensor understood; the reply varies by firmware.
      step.send = issue(Stage::quit);
      break;
    case Stage::quit:
      if (status != "00") return refuse("QT");
      step.send = issue(Stage::version);
      break;
    case Stage::version:
      if (status != "00") return refuse("VV");
      step.send = issue(Stage::parameters);
      break;
    case Stage::parameters: {
      if (status != "00") return refuse("PP");
      auto parsed = parse_parameters(reply);
      if (!parsed) {
        step.failure = "PP reply unreadable: " + parsed.error_text();
        return step;
      }
      parameters_ = std::move(parsed).value();
      if (const auto fits = resolve_steps(*parameters_); !fits) {
        step.failure = fits.error_text();
        step.configuration = true;
        return step;
      }
      step.send = issue(Stage::state);
      break;
    }
    case Stage::state:
      if (status != "00") step.warning = "II refused with status " + shown;
      step.send = issue(Stage::tm_enter);
      break;
    case Stage::tm_enter:
      if (status == "00" || status == "02") {
        step.send = issue(Stage::tm_sample);
      } else {
        step.warning = "TM0 refused with status " + shown + ": device clock bootstraps from scan arrival times";
        step.send = issue(Stage::laser_on);
      }
      break;
    case Stage::tm_sample:
      if (status != "00") {
        step.warning = "TM1 refused with status " + shown;
        step.send = issue(Stage::tm_leave);
      } else if (++samples_taken_ < kTimeSyncSamples) {
        step.send = issue(Stage::tm_sample);
      } else {
        step.send = issue(Stage::tm_leave);
      }
      break;
    case Stage::tm_leave:
      if (status != "00" && status != "03") step.warning = "TM2 refused with status " + shown;
      step.send = issue(Stage::laser_on);
      break;
    case Stage::laser_on:
      if (status != "00" && status != "02") return refuse("BM");
      step.send = issue(Stage::stream);
      break;
    case Stage::stream:
      if (status != "00" && request_.intensities) {
        // Models without intensities (the URG-04LX-UG01) do not know ME: say what to change.
        step.failure = "ME (ranges and intensities) refused with status " + shown + " (" +
                       std::string(status_meaning(reply.command(), status)) + ") by the " +
                       (parameters_ ? escape_bytes(parameters_->model) : std::string("sensor")) +
                       ": it may have no intensities; set laser.intensities = false";
        step.configuration = true;
        return step;
      }
      if (status != "00") return refuse("stream command");
      stage_ = Stage::streaming;
      step.streaming = true;
      break;
    case Stage::streaming: break;
  }
  return step;
}

}  // namespace ugvwatch::hokuyo
