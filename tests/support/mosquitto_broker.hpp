// Test support: Debian's mosquitto broker as a child process on a loopback port of its own, with a
// configuration file and directory of its own (no system service, nothing persisted), that a test
// can kill and start again on the same port.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "support/child_process.hpp"
#include "support/temp_dir.hpp"

namespace ugvwatch::testing {

// A TCP port of the loopback that nobody listens on at this moment.
inline std::uint16_t free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
    throw std::runtime_error("no free loopback port");
  ::close(fd);
  return ntohs(address.sin_port);
}

inline std::uint16_t free_loopback_port_besides(std::uint16_t taken) {
  auto port = free_loopback_port();
  while (port == taken) port = free_loopback_port();
  return port;
}

inline bool accepts_connections(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(port);
  const bool ok = fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  if (fd >= 0) ::close(fd);
  return ok;
}

struct BrokerUser {
  std::string name;
  std::string password;
};

// A second listener, with TLS, on a port of its own (tls_port()): the broker's certificate and key,
// the CA that client certificates are checked against, and whether a client must present one.
struct BrokerTls {
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  bool require_client_certificate = false;
};

class MosquittoBroker {
 public:
  // With a user: anonymous clients are refused and that user needs its password.
  explicit MosquittoBroker(std::optional<BrokerUser> user = std::nullopt,
                           std::optional<BrokerTls> tls = std::nullopt)
      : port_(free_loopback_port()),
        tls_port_(tls ? free_loopback_port_besides(port_) : 0),
        dir_("ugvwatch-broker") {
    std::ofstream conf(dir_ / "mosquitto.conf");
    if (tls) {
      conf << "listener " << tls_port_ << " 127.0.0.1\n"
           << "cafile " << tls->ca_file << "\ncertfile " << tls->cert_file << "\nkeyfile " << tls->key_file
           << "\n"
           << "require_certificate " << (tls->require_client_certificate ? "true" : "false") << "\n";
    }
    conf << "listener " << port_ << " 127.0.0.1\n"
         << "persistence false\n"
         << "log_dest stderr\nlog_type error\nlog_type warning\n"
         // Run as root (a test in a container), it would switch to the "mosquitto" user, which
         // cannot read this directory.
         << "user root\n";
    if (user) {
      const auto passwords = dir_ / "passwords";
      ChildProcess hash({UGVWATCH_MOSQUITTO_PASSWD_PATH, "-c", "-b", passwords.string(), user->name, user->password});
      if (hash.finish(std::chrono::seconds(10)) != 0) throw std::runtime_error("mosquitto_passwd: " + hash.err());
      conf << "allow_anonymous false\npassword_file " << passwords.string() << "\n";
    } else {
      conf << "allow_anonymous true\n";
    }
    conf.close();
    start();
  }
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::uint16_t tls_port() const { return tls_port_; }
  [[nodiscard]] std::string url() const { return "mqtt://127.0.0.1:" + std::to_string(port_); }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_.path(); }

  // Starts it (again, on the same port) and returns once it accepts connections.
  void start() {
    process_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{UGVWATCH_MOSQUITTO_PATH, "-c", (dir_ / "mosquitto.conf").string()});
    if (!process_->started()) throw std::runtime_error("mosquitto did not start");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!accepts_connections(port_) || (tls_port_ != 0 && !accepts_connections(tls_port_))) {
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("mosquitto does not listen on port " + std::to_string(port_));
      process_->read_for(std::chrono::milliseconds(20));
    }
  }
  // SIGKILL: the broker is gone at once, as in a crash or a power cut.
  void kill() {
    if (!process_) return;
    ::kill(process_->pid(), SIGKILL);
    process_->finish(std::chrono::seconds(5));
    process_.reset();
  }

 private:
  std::uint16_t port_;
  std::uint16_t tls_port_;
  TempDir dir_;  // before process_: the broker stops before its directory goes
  std::unique_ptr<ChildProcess> process_;
};

}  // namespace ugvwatch::testing
