# Tracking: Kalman filters per person, optimal association, track management, and the CLEAR-MOT
# metrics. Depends on nothing but Eigen and the configuration's structs, so that the daemon links it
# without the simulator; the evaluation on the simulator is a library of its own.
ugvwatch_add_module(ugvwatch_tracking
  SOURCES
    assignment_solver.cpp
    odometry.cpp
    tracker_params.cpp
    constant_velocity_filter.cpp
    tracker.cpp
    clear_mot.cpp
  PUBLIC_LIBS Eigen3::Eigen)

add_subdirectory(evaluation)
