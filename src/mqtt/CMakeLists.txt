# The fleet output over MQTT (docs/mqtt.md), on Debian's libmosquitto.
ugvwatch_add_module(ugvwatch_mqtt
  SOURCES outgoing_queue.cpp mosquitto_client.cpp mqtt_output.cpp mqtt_subscriber.cpp
  PUBLIC_LIBS ugvwatch_common ugvwatch_output
  PRIVATE_LIBS PkgConfig::MOSQUITTO)
