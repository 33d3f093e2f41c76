ugvwatch_add_module(ugvwatch_config
  SOURCES
    address.cpp
    changes.cpp
    config.cpp
    consistency.cpp
    errors.cpp
    load.cpp
    overrides.cpp
    schema.cpp
    to_toml.cpp
    toml_text.cpp
  PUBLIC_LIBS tomlplusplus::tomlplusplus ugvwatch_common)
