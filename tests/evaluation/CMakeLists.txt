find_package(ZLIB REQUIRED)

ugvwatch_test(test_evaluation
  SOURCES
    test_laser_dataset.cpp
    test_metrics.cpp
    test_plot_table.cpp
    test_real_scans.cpp
    test_real_corpus.cpp
    test_train_laser.cpp
  LIBS ugvwatch_evaluation ZLIB::ZLIB ${OpenCV_LIBS})

# The fusion evaluation renders camera frames: the pedestrian sprites are built once into the build tree.
ugvwatch_test(test_fusion_evaluation
  SOURCES
    test_fusion_counting.cpp
    test_fusion_dataset.cpp
  LIBS ugvwatch_evaluation ugvwatch_wiring ${OpenCV_LIBS})
target_compile_definitions(test_fusion_evaluation PRIVATE UGVWATCH_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/cache")
