ugvwatch_benchmark(bench_mqtt SOURCES ${CMAKE_CURRENT_LIST_DIR}/mqtt_bench.cpp
  LIBS ugvwatch_daemon ugvwatch_mqtt ugvwatch_sim_sources ugvwatch_output ugvwatch_sim_camera)
