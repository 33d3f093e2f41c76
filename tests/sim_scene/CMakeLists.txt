ugvwatch_test(test_sim_scene
  SOURCES
    test_geometry.cpp
    test_sensor_model.cpp
    test_scene_geometry.cpp
    test_mixed_pixels.cpp
    test_people.cpp
    test_platform.cpp
    test_scenarios.cpp
  LIBS ugvwatch_sim_scene
  SEQUENTIAL)
