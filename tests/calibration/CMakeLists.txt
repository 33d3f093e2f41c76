ugvwatch_test(test_calibration
  SOURCES
    synthetic_views.cpp
    test_checkerboard.cpp
    test_camera_calibration.cpp
    test_extrinsic_calibration.cpp
    test_views_file.cpp
    test_calibration_toml.cpp
    test_views_recording.cpp
  LIBS ugvwatch_calibration ugvwatch_config ugvwatch_replay_laser ugvwatch_sim_sources opencv_calib3d
       opencv_imgproc opencv_imgcodecs
  TIMEOUT 300)

# The two subcommands end to end need the built command-line tool (absent from a partial build).
if(TARGET ugvwatch)
  ugvwatch_test(test_calibration_cli SOURCES synthetic_views.cpp test_calibration_cli.cpp
    LIBS ugvwatch_calibration ugvwatch_config opencv_calib3d opencv_imgproc opencv_imgcodecs
    TIMEOUT 300)
  target_compile_definitions(test_calibration_cli PRIVATE UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>")
  add_dependencies(test_calibration_cli ugvwatch)
endif()
