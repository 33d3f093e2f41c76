ugvwatch_add_module(ugvwatch_pipeline
  SOURCES scan_frame_synchronizer.cpp alarm_confirmation.cpp human_hysteresis.cpp pipeline.cpp
  PUBLIC_LIBS ugvwatch_common ugvwatch_laser ugvwatch_fusion Boost::headers Threads::Threads)
