ugvwatch_benchmark(bench_laser SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/laser_bench.cpp LIBS ugvwatch_laser ugvwatch_evaluation opencv_core)
