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
    cutout.cpp
    cnn_model.cpp
    classifier.cpp
    laser_detector.cpp
  PUBLIC_LIBS ugvwatch_common
  # The cutout network runs in OpenCV's dnn module; its headers stay out of the laser's public ones.
  PRIVATE_LIBS opencv_core opencv_dnn)
