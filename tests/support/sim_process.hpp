// `ugvwatch sim` as a process of its own: a simulated UTM-30LX-EW on a free loopback port, so that
// its threads are not the test's. Needs UGVWATCH_CLI_PATH, the built `ugvwatch`.
#pragma once

#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/temp_dir.hpp"

namespace ugvwatch::testing {

// `ugvwatch sim` on a free loopback port, with `faults` (its command-line flags).
class SimProcess {
 public:
  // Serves for `seconds`, then ends by itself (a test that dies leaves no server behind for long).
  explicit SimProcess(const std::vector<std::string>& faults = {}, int seconds = 60)
      : process_(argv(faults, seconds)) {
    const std::string prefix = "UTM-30LX-EW on tcp://127.0.0.1:";
    if (!process_.wait_for_stdout(prefix, std::chrono::seconds(20))) throw std::runtime_error("sim did not start: " + process_.err());
    // Up to the end of that line: the port is what follows the prefix.
    process_.wait_for_stdout("\n", std::chrono::seconds(1));
    const auto& out = process_.out();
    port_ = static_cast<std::uint16_t>(std::stoi(out.substr(out.find(prefix) + prefix.size())));
  }
  ~SimProcess() { ::kill(process_.pid(), SIGTERM); }
  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::string address() const { return "tcp://127.0.0.1:" + std::to_string(port_); }

 private:
  static std::vector<std::string> argv(const std::vector<std::string>& faults, int seconds) {
    std::vector<std::string> a = {UGVWATCH_CLI_PATH, "sim",     "--port",    "0", "--scene", "gym_static",
                                  "--seconds",       std::to_string(seconds)};
    a.insert(a.end(), faults.begin(), faults.end());
    return a;
  }
  ChildProcess process_;
  std::uint16_t port_ = 0;
};

// `ugvwatch sim --pty LINK`: the simulated sensor on a pseudo-terminal behind a link of this
// test's own in the temporary directory, as a USB scanner behind its /dev/serial/by-id name.
class PtySimProcess {
 public:
  explicit PtySimProcess(const std::vector<std::string>& flags = {}, int seconds = 60)
      : link_((dir_ / "pty").string()), process_(argv(link_, flags, seconds)) {
    const std::string line = " on serial://" + link_;
    if (!process_.wait_for_stdout(line, std::chrono::seconds(20)))
      throw std::runtime_error("sim --pty did not start: " + process_.err());
    process_.wait_for_stdout("\n", std::chrono::seconds(1));
  }
  ~PtySimProcess() {
    ::kill(process_.pid(), SIGTERM);
    process_.finish(std::chrono::seconds(5));
  }
  [[nodiscard]] const std::string& link() const { return link_; }
  [[nodiscard]] std::string address() const { return "serial://" + link_; }
  ChildProcess& process() { return process_; }

 private:
  static std::vector<std::string> argv(const std::string& link, const std::vector<std::string>& flags, int seconds) {
    std::vector<std::string> a = {UGVWATCH_CLI_PATH, "sim", "--pty", link, "--scene", "gym_static",
                                  "--seconds", std::to_string(seconds)};
    a.insert(a.end(), flags.begin(), flags.end());
    return a;
  }
  TempDir dir_{"ugvwatch-sim-pty"};
  std::string link_;
  ChildProcess process_;
};

}  // namespace ugvwatch::testing
