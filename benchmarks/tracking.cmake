ugvwatch_benchmark(bench_tracking SOURCES ${CMAKE_CURRENT_LIST_DIR}/tracking_bench.cpp LIBS ugvwatch_tracking ugvwatch_wiring)
