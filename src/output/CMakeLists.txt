ugvwatch_add_module(ugvwatch_output
  SOURCES
    alarm_publisher.cpp
    background_resolver.cpp
    datagram_encoder.cpp
    datagram_parser.cpp
    datagram_receiver.cpp
    json_text.cpp
    message_line.cpp
    network_interface.cpp
    sequence_tracker.cpp
    socket_address.cpp
    udp_sender.cpp
  PUBLIC_LIBS ugvwatch_common ugvwatch_config Boost::headers
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
