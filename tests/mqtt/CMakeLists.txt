# The MQTT fleet output. The queue and the topic numbering need no broker; the rest runs Debian's mosquitto broker on a
# loopback port of its own (tests/support/mosquitto_broker.hpp).
ugvwatch_test(test_mqtt_units SOURCES test_outgoing_queue.cpp test_topic_numbering.cpp LIBS ugvwatch_mqtt ugvwatch_wiring TIMEOUT 60)

find_program(UGVWATCH_MOSQUITTO_BROKER mosquitto PATHS /usr/sbin NO_DEFAULT_PATH)
find_program(UGVWATCH_MOSQUITTO_PASSWD mosquitto_passwd)
if(UGVWATCH_MOSQUITTO_BROKER AND UGVWATCH_MOSQUITTO_PASSWD)
  # The client alone (builds without the daemon: the sanitizer trees check its threads cheaply).
  ugvwatch_test(test_mqtt_client SOURCES test_mqtt_client.cpp test_mqtt_tls.cpp LIBS ugvwatch_mqtt TIMEOUT 60)
  target_compile_definitions(test_mqtt_client PRIVATE UGVWATCH_MOSQUITTO_PATH="${UGVWATCH_MOSQUITTO_BROKER}"
    UGVWATCH_MOSQUITTO_PASSWD_PATH="${UGVWATCH_MOSQUITTO_PASSWD}")
  ugvwatch_test(test_mqtt_broker SOURCES test_mqtt_daemon.cpp
    LIBS ugvwatch_mqtt ugvwatch_daemon ugvwatch_sim_sources ugvwatch_output TIMEOUT 120)
  target_compile_definitions(test_mqtt_broker PRIVATE UGVWATCH_DAEMON_PATH="$<TARGET_FILE:ugvwatchd>"
    UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>" UGVWATCH_MOSQUITTO_PATH="${UGVWATCH_MOSQUITTO_BROKER}"
    UGVWATCH_MOSQUITTO_PASSWD_PATH="${UGVWATCH_MOSQUITTO_PASSWD}")
  add_dependencies(test_mqtt_broker ugvwatchd ugvwatch)
else()
  message(WARNING "mosquitto not found (tools/install-deps installs it): the MQTT broker tests are not built")
endif()
