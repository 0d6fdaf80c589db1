draftlab_test(serial SOURCES watchdog_test.cpp port_test.cpp logger_test.cpp DEPS draftlab::serial util)
