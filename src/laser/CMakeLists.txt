ugvwatch_add_module(ugvwatch_laser
  SOURCES
    points.cpp
    cluster.cpp
    segmentation.cpp
    basis_features.cpp
    feature_sets.cpp
    context_features.cpp
    feature_matrix.cpp
    boosting.cpp
    calibration.cpp
    model.cpp
    training.cpp
    model_io.cpp
    laser_detector.cpp
  PUBLIC_LIBS ugvwatch_common)
