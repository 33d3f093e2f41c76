ugvwatch_test(test_vision
  SOURCES
    test_projection.cpp
    test_roi.cpp
    test_binomial_rule.cpp
    test_hog_classifier.cpp
    test_model_io.cpp
    test_adaptive_roi.cpp
    test_semi_synthetic.cpp
    test_vision_equivalence.cpp
    test_svm_training.cpp
    test_frame_size.cpp
  LIBS ugvwatch_vision ugvwatch_vision_training ugvwatch_vision_synthesis ugvwatch_wiring opencv_calib3d opencv_imgcodecs
  TIMEOUT 300
  SEQUENTIAL)
# The pedestrian sprites are cut out of OpenCV's sample video once and kept here.
target_compile_definitions(test_vision PRIVATE UGVWATCH_VISION_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/vision-cache")
