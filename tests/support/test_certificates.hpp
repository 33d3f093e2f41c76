// Test support: a certificate authority of the test's own and certificates it signed, made with
// the openssl command (Debian's openssl, installed by tools/install-deps) in a directory of their
// own: a server certificate for 127.0.0.1 and a client certificate, both EC P-256 (fast to make).
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/temp_dir.hpp"

namespace ugvwatch::testing {

class TestCertificates {
 public:
  TestCertificates() : dir_("ugvwatch-certs") {
    openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
             path("ca.key"), "-out", path("ca.pem"), "-days", "2", "-subj", "/CN=ugvwatch test CA"});
    std::ofstream(dir_ / "server.ext") << "subjectAltName=IP:127.0.0.1\n";
    sign("server", "127.0.0.1", path("server.ext"));
    std::ofstream(dir_ / "client.ext") << "extendedKeyUsage=clientAuth\n";
    sign("client", "ugvwatch test client", path("client.ext"));
  }

  [[nodiscard]] std::string ca_file() const { return path("ca.pem"); }
  [[nodiscard]] std::string server_cert() const { return path("server.pem"); }
  [[nodiscard]] std::string server_key() const { return path("server.key"); }
  [[nodiscard]] std::string client_cert() const { return path("client.pem"); }
  [[nodiscard]] std::string client_key() const { return path("client.key"); }

 private:
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }

  void sign(const std::string& name, const std::string& common_name, const std::string& extensions) {
    openssl({"req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
             path(name + ".key"), "-out", path(name + ".csr"), "-subj", "/CN=" + common_name});
    openssl({"x509", "-req", "-in", path(name + ".csr"), "-CA", path("ca.pem"), "-CAkey", path("ca.key"),
             "-CAcreateserial", "-out", path(name + ".pem"), "-days", "2", "-extfile", extensions});
  }

  static void openssl(std::vector<std::string> args) {
    args.insert(args.begin(), "openssl");
    ChildProcess run(args);
    if (run.finish(std::chrono::seconds(30)) != 0)
      throw std::runtime_error("openssl " + args[1] + ": " + run.err());
  }

  TempDir dir_;
};

}  // namespace ugvwatch::testing
