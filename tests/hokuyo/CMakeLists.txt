ugvwatch_test(test_hokuyo_codec SOURCES test_scip_codec.cpp LIBS ugvwatch_hokuyo SEQUENTIAL)
ugvwatch_test(test_hokuyo_driver SOURCES test_driver_socket.cpp LIBS ugvwatch_hokuyo ugvwatch_sim_sensor TIMEOUT 60)
# Through a pty, the driver's stamps are checked against the sensor's clock within milliseconds.
ugvwatch_test(test_hokuyo_serial SOURCES test_driver_serial.cpp LIBS ugvwatch_hokuyo ugvwatch_sim_sensor TIMEOUT 60 RUN_SERIAL)
ugvwatch_test(test_hokuyo_clock SOURCES test_device_clock.cpp LIBS ugvwatch_hokuyo SEQUENTIAL)
ugvwatch_test(test_hokuyo_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS ugvwatch_hokuyo SEQUENTIAL)
