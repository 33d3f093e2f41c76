ugvwatch_benchmark(bench_daemon SOURCES ${CMAKE_CURRENT_LIST_DIR}/daemon_bench.cpp
  LIBS ugvwatch_daemon ugvwatch_sim_sources ugvwatch_output ugvwatch_sim_camera)
