ugvwatch_test(test_calibration
  SOURCES
    synthetic_views.cpp
    test_checkerboard.cpp
    test_camera_calibration.cpp
    test_extrinsic_calibration.cpp
    test_views_file.cpp
    test_calibration_toml.cpp
  LIBS ugvwatch_calibration ugvwatch_config opencv_calib3d opencv_imgproc opencv_imgcodecs
  TIMEOUT 300)

