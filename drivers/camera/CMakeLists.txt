# The camera interface, the mono8 conversions and the backends. Each backend library comes from a
# Debian package through pkg-config (tools/install-deps).
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET libdc1394-2)

ugvwatch_add_module(ugvwatch_camera
  SOURCES
    camera_factory.cpp
    frame_timing.cpp
    mono8_converter.cpp
    simulated_camera.cpp
    threaded_camera.cpp
    aravis/aravis_backend.cpp
    aravis/gvcp_probe.cpp
    dc1394/dc1394_backend.cpp
    v4l2/v4l2_backend.cpp
  PUBLIC_LIBS ugvwatch_common opencv_core
  PRIVATE_LIBS PkgConfig::ARAVIS PkgConfig::DC1394 opencv_imgproc)
