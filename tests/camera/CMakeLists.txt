ugvwatch_test(test_camera
  SOURCES
    test_mono8_converter.cpp
    test_frame_timing.cpp
    test_threaded_camera.cpp
    test_simulated_camera.cpp
    test_missing_cameras.cpp
    test_v4l2_device.cpp
    test_camera_recording.cpp
    test_recorded_camera.cpp
  LIBS ugvwatch_camera ugvwatch_replay_camera opencv_imgcodecs opencv_imgproc
  TIMEOUT 120)
# The backend-neutral driver loop and the timestamp arithmetic are tested through their own headers.
target_include_directories(test_camera PRIVATE ${PROJECT_SOURCE_DIR}/drivers/camera)
# Aravis' fake GigE camera answers on the loopback's GVCP port, which only one camera can hold.
ugvwatch_test(test_camera_gige
  SOURCES test_aravis_fake_camera.cpp test_aravis_threads.cpp
  LIBS ugvwatch_camera opencv_imgproc
  TIMEOUT 120 RESOURCE_LOCK gige_loopback)
target_include_directories(test_camera_gige PRIVATE ${PROJECT_SOURCE_DIR}/drivers/camera)
