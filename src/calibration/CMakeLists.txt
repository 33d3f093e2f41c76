# Calibration: camera intrinsics from checkerboard images, laser-camera extrinsics from board views.
ugvwatch_add_module(ugvwatch_calibration
  SOURCES
    intrinsics.cpp
    checkerboard.cpp
    image_list.cpp
    camera_calibration.cpp
    board_plane.cpp
    extrinsic_calibration.cpp
    scan_selection.cpp
    views_file.cpp
    calibration_toml.cpp
    laser_overlay.cpp
  PUBLIC_LIBS ugvwatch_config Eigen3::Eigen opencv_core
  PRIVATE_LIBS ugvwatch_laser ugvwatch_replay_laser nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
               opencv_calib3d)
