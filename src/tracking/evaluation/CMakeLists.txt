# The tracker on the scene simulator, scored with CLEAR-MOT: a library of its own so that the daemon
# links the tracker without the simulator.
ugvwatch_add_module(ugvwatch_tracking_evaluation
  SOURCES tracking_evaluation.cpp
  PUBLIC_LIBS ugvwatch_tracking ugvwatch_evaluation ugvwatch_laser ugvwatch_sim_scene
  PRIVATE_LIBS fmt::fmt)
