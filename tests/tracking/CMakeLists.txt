ugvwatch_test(test_tracking
  SOURCES
    test_assignment_solver.cpp
    test_odometry.cpp
    test_constant_velocity_filter.cpp
    test_tracker.cpp
    test_clear_mot.cpp
  LIBS ugvwatch_tracking ugvwatch_wiring
  SEQUENTIAL)
ugvwatch_test(test_tracking_evaluation
  SOURCES test_tracking_evaluation.cpp
  LIBS ugvwatch_tracking_evaluation ugvwatch_wiring
  TIMEOUT 300
  SEQUENTIAL)
