# Wiring: configuration in, configured parts out. Shared by ugvwatchd and ugvwatch.
find_package(ZLIB REQUIRED)
ugvwatch_add_module(ugvwatch_wiring
  SOURCES sensor_options.cpp laser_options.cpp model_location.cpp vision_options.cpp tracking_options.cpp alarm_options.cpp
          view_options.cpp mqtt_options.cpp
  PUBLIC_LIBS ugvwatch_config ugvwatch_hokuyo ugvwatch_laser ugvwatch_vision ugvwatch_tracking ugvwatch_output ugvwatch_mqtt
    ugvwatch_view_stream
  PRIVATE_LIBS ZLIB::ZLIB)
# Where the installed models are when the configuration names none (model_location.hpp).
target_compile_definitions(ugvwatch_wiring PRIVATE UGVWATCH_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
