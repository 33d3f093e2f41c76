ugvwatch_test(config_test
  SOURCES
    address_test.cpp
    changes_test.cpp
    defaults_test.cpp
    errors_test.cpp
    mqtt_settings_test.cpp
    overrides_test.cpp
    to_toml_test.cpp
  LIBS ugvwatch_config
  SEQUENTIAL)
