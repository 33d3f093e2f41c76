# The camera side of recordings: the recorder tap on a live camera, the replay of camera.rec, and
# the camera that plays a recording as if live (camera.backend = "replay").
ugvwatch_add_module(ugvwatch_replay_camera
  SOURCES camera_recorder.cpp camera_replay.cpp recorded_camera.cpp
  PUBLIC_LIBS ugvwatch_replay ugvwatch_camera Boost::boost)
