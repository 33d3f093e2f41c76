ugvwatch_add_module(ugvwatch_fusion SOURCES fusion.cpp)
