ugvwatch_test(test_config
  SOURCES
    test_address.cpp
    test_changes.cpp
    test_defaults.cpp
    test_errors.cpp
    test_mqtt_settings.cpp
    test_overrides.cpp
    test_to_toml.cpp
    test_view_settings.cpp
  LIBS ugvwatch_config
  SEQUENTIAL)
