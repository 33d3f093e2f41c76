#include "mosquitto_client.hpp"

#include <cstring>
#include <mutex>

namespace ugvwatch::mqtt {

std::string BrokerOptions::url() const {
  const bool v6 = host.find(':') != std::string::npos;
  return std::string(tls ? "mqtts://" : "mqtt://") + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

NodeTopics NodeTopics::of(const std::string& node) {
  const auto prefix = "ugvwatch/" + node + "/";
  return {prefix + "detection", prefix + "heartbeat", prefix + "status"};
}

namespace detail {

namespace {
// mosquitto_lib_init is not thread-safe and sets up OpenSSL: once per process, never undone
// (mosquitto_lib_cleanup would pull TLS from under another client still running).
void init_library() {
  static std::once_flag once;
  std::call_once(once, [] { mosquitto_lib_init(); });
}
}  // namespace

output::Result<MosquittoPtr> make_client(const BrokerOptions& options, const std::string& client_id, void* owner) {
  init_library();
  MosquittoPtr client(mosquitto_new(client_id.c_str(), true, owner));
  if (!client) return output::Error{"mqtt: cannot create a client: " + std::string(std::strerror(errno))};
  mosquitto_int_option(client.get(), MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  if (const int rc = mosquitto_threaded_set(client.get(), true); rc != MOSQ_ERR_SUCCESS)
    return output::Error{"mqtt: " + describe_failure(rc, errno)};
  if (!options.username.empty()) {
    const int rc = mosquitto_username_pw_set(client.get(), options.username.c_str(),
                                             options.password.empty() ? nullptr : options.password.c_str());
    if (rc != MOSQ_ERR_SUCCESS) return output::Error{"mqtt.username: " + describe_failure(rc, errno)};
  }
  if (options.tls) {
    const char* ca = options.ca_file.empty() ? nullptr : options.ca_file.c_str();
    if (ca == nullptr) mosquitto_int_option(client.get(), MOSQ_OPT_TLS_USE_OS_CERTS, 1);
    if (ca != nullptr || !options.cert_file.empty()) {
      // libmosquitto wants a CA file or directory with a client certificate; the system's
      // directory when only the certificate is given.
      const char* ca_dir = ca == nullptr ? "/etc/ssl/certs" : nullptr;
      const int rc = mosquitto_tls_set(client.get(), ca, ca_dir,
                                       options.cert_file.empty() ? nullptr : options.cert_file.c_str(),
                                       options.key_file.empty() ? nullptr : options.key_file.c_str(), nullptr);
      if (rc != MOSQ_ERR_SUCCESS)
        return output::Error{"mqtt.ca_file/cert_file/key_file: " + describe_failure(rc, errno) +
                             " (a file that cannot be read?)"};
    }
  }
  return client;
}

std::string describe_failure(int rc, int saved_errno) {
  std::string text = rc == MOSQ_ERR_ERRNO ? std::strerror(saved_errno) : mosquitto_strerror(rc);
  if (!text.empty() && text.back() == '.') text.pop_back();  // it goes inside a sentence
  // libmosquitto keeps OpenSSL's own reason to itself; these are what a TLS failure comes down to.
  if (rc == MOSQ_ERR_TLS)
    text +=
        " (a broker certificate not signed by mqtt.ca_file or not for this host, or one the broker wants "
        "from the client)";
  return text;
}

std::string describe_refusal(int connack_code) {
  std::string text = std::string(refused_prefix) + mosquitto_connack_string(connack_code);
  if (!text.empty() && text.back() == '.') text.pop_back();
  // MQTT 3.1.1: 4 = bad user name or password, 5 = not authorised.
  if (connack_code == 4 || connack_code == 5) text += " (check mqtt.username and mqtt.password_file)";
  return text;
}

}  // namespace detail
}  // namespace ugvwatch::mqtt
