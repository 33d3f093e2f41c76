# Laser scene simulator: pure library code (world, people, platform, sensor model, scenarios).
ugvwatch_add_module(ugvwatch_sim_scene
  SOURCES
    scene/random.cpp
    scene/geometry2d.cpp
    scene/material.cpp
    scene/world.cpp
    scene/person.cpp
    scene/platform.cpp
    scene/sensor_model.cpp
    scene/angular_index.cpp
    scene/scenarios.cpp
    scene/scene_simulator.cpp
  PUBLIC_LIBS ugvwatch_common)

# A camera's view of a simulated scene (semi-synthetic frames), and that camera served over GigE
# Vision by Aravis' fake camera for `ugvwatch sim --camera`.
ugvwatch_add_module(ugvwatch_sim_camera
  SOURCES
    camera/scene_frame_renderer.cpp
  PUBLIC_LIBS ugvwatch_sim_scene ugvwatch_vision_synthesis ugvwatch_config)
