ugvwatch_test(test_laser
  SOURCES
    test_points.cpp
    test_features.cpp
    test_context_features.cpp
    test_segmentation.cpp
    test_boosting.cpp
    test_calibration.cpp
    test_training.cpp
    test_model_io.cpp
    test_laser_detector.cpp
    test_cutout.cpp
    test_ensemble.cpp
  LIBS ugvwatch_laser
  SEQUENTIAL)
