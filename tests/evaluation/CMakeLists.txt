find_package(ZLIB REQUIRED)

ugvwatch_test(test_evaluation
  SOURCES
    test_laser_dataset.cpp
    test_metrics.cpp
    test_plot_table.cpp
    test_real_scans.cpp
    test_real_corpus.cpp
    test_train_laser.cpp
    test_held_out_comparison.cpp
  LIBS ugvwatch_evaluation ZLIB::ZLIB ${OpenCV_LIBS}
  SEQUENTIAL)

# Trains tiny networks with tools/train-laser-cnn (PyTorch) on both cores' worth of threads.
ugvwatch_test(test_cutout_network
  SOURCES test_cutout_network.cpp
  LIBS ugvwatch_evaluation ugvwatch_sim_scene nlohmann_json::nlohmann_json
  TIMEOUT 600
  SEQUENTIAL)

# The fusion evaluation renders camera frames: the pedestrian sprites are built once into the build tree.
ugvwatch_test(test_fusion_evaluation
  SOURCES
    test_fusion_counting.cpp
    test_fusion_dataset.cpp
  LIBS ugvwatch_evaluation ugvwatch_wiring ${OpenCV_LIBS})
target_compile_definitions(test_fusion_evaluation PRIVATE UGVWATCH_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/cache")

# train-laser --hold-out-block and eval --held-out as processes: the built command-line tool.
if(TARGET ugvwatch)
  ugvwatch_test(test_held_out_cli SOURCES test_held_out_cli.cpp LIBS ugvwatch_evaluation TIMEOUT 300)
  target_compile_definitions(test_held_out_cli PRIVATE UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>")
  add_dependencies(test_held_out_cli ugvwatch)
endif()
