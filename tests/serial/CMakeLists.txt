draftlab_test(serial
  SOURCES watchdog_test.cpp port_test.cpp logger_test.cpp log_bad_input_test.cpp plan_walker_test.cpp
          live_e2e_test.cpp live_support.cpp
  DEPS draftlab::serial draftlab::store draftlab_testing SQLite::SQLite3 util)
target_compile_definitions(test_serial PRIVATE DRAFTLAB_MSI_SIM="$<TARGET_FILE:msi-sim>")
add_dependencies(test_serial draftlab msi-sim)
