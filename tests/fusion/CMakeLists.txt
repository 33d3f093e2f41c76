ugvwatch_test(test_fusion SOURCES test_fusion.cpp LIBS ugvwatch_fusion SEQUENTIAL)
