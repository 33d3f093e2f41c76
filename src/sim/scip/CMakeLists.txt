# The simulated UTM-30LX-EW (SCIP 2.0 over TCP) and the scan sources that feed it.
ugvwatch_add_module(ugvwatch_sim_sensor
  SOURCES scip_replies.cpp sensor_profile.cpp simulated_sensor.cpp
  PUBLIC_LIBS ugvwatch_hokuyo Boost::headers Threads::Threads)

ugvwatch_add_module(ugvwatch_sim_sources
  SOURCES scene_scan_source.cpp scan_list_source.cpp recording_synthesizer.cpp recording_scan_source.cpp
  PUBLIC_LIBS ugvwatch_sim_sensor ugvwatch_sim_scene ugvwatch_replay ugvwatch_replay_laser)
