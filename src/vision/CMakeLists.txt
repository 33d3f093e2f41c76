# Vision module: projection, ROIs, HOG + linear SVM, the adaptive method, training.
ugvwatch_add_module(ugvwatch_vision
  SOURCES
    camera_model.cpp
    cluster_projection.cpp
    roi.cpp
    hog_classifier.cpp
    hog_block_grid.cpp
    svm_model.cpp
    model_io.cpp
    binomial_rule.cpp
    adaptive_roi.cpp
    vision_detector.cpp
    frame_size.cpp
  PUBLIC_LIBS ugvwatch_laser Eigen3::Eigen opencv_core opencv_imgproc opencv_objdetect
  PRIVATE_LIBS ugvwatch_common)
# Training a model from image files (`ugvwatch train-vision`): apart, so that the daemon, which
# only classifies, loads neither OpenCV's image codecs nor its machine-learning library.
ugvwatch_add_module(ugvwatch_vision_training
  SOURCES svm_training.cpp
  PUBLIC_LIBS ugvwatch_vision
  PRIVATE_LIBS ugvwatch_common opencv_ml opencv_imgcodecs)
add_subdirectory(synthesis)
# The HOG's row loops are the vision stage's hot path; -O3 lets GCC vectorise them (-O2's cost
# model leaves loops of unknown length scalar).
set_source_files_properties(hog_block_grid.cpp PROPERTIES COMPILE_OPTIONS -O3)
