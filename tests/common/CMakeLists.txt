ugvwatch_test(test_common SOURCES test_escape.cpp test_repeat_limiter.cpp LIBS ugvwatch_common)
