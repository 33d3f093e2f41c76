ugvwatch_test(test_common SOURCES test_escape.cpp test_repeat_limiter.cpp test_grey_jpeg.cpp
  LIBS ugvwatch_common opencv_imgcodecs opencv_imgproc opencv_core SEQUENTIAL)

# The layering of docs/design.md, checked on the sources (tools/check-layering).
add_test(NAME "structure: drivers and detection modules include no configuration, drivers no detection"
         COMMAND ${PROJECT_SOURCE_DIR}/tools/check-layering)
add_test(NAME "structure: no test name holds a semicolon, which ctest would cut into a test of nothing"
         COMMAND ${PROJECT_SOURCE_DIR}/tools/check-test-names)
