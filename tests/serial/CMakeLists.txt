draftlab_test(serial SOURCES watchdog_test.cpp port_test.cpp logger_test.cpp log_bad_input_test.cpp plan_walker_test.cpp
  DEPS draftlab::serial draftlab_testing util)
add_dependencies(test_serial draftlab)
