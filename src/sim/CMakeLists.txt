# Laser scene simulator: pure library code (world, people, platform, sensor model, scenarios).
ugvwatch_add_module(ugvwatch_sim_scene
  SOURCES
    scene/random.cpp
    scene/geometry2d.cpp
    scene/material.cpp
    scene/world.cpp
    scene/person.cpp
    scene/random_body.cpp
    scene/platform.cpp
    scene/sensor_model.cpp
    scene/angular_index.cpp
    scene/scenarios.cpp
    scene/scene_simulator.cpp
  PUBLIC_LIBS ugvwatch_common)

# A camera's view of a simulated scene (semi-synthetic frames), and that camera served over GigE
# Vision by Aravis' fake camera for `ugvwatch sim --camera`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
ugvwatch_add_module(ugvwatch_sim_camera
  SOURCES
    camera/scene_frame_renderer.cpp
    camera/fake_gige_camera.cpp
  PUBLIC_LIBS ugvwatch_sim_scene ugvwatch_vision_synthesis ugvwatch_config
  PRIVATE_LIBS ugvwatch_common PkgConfig::ARAVIS)
