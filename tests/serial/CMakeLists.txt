draftlab_test(serial
  SOURCES watchdog_test.cpp port_test.cpp logger_test.cpp log_bad_input_test.cpp
          live_e2e_test.cpp live_support.cpp field_session_test.cpp store_ingest_test.cpp
  DEPS draftlab::serial draftlab::store draftlab_testing SQLite::SQLite3 util
  # A simulator streams in real time and the logger must keep up (lines per second, silence
  # thresholds): under the DEM simulations' load on both cores they missed their timing in CI
  # runs, so they take the simulations' lock and run one at a time, never beside a simulation.
  PROPERTIES RESOURCE_LOCK dem_bed_or_realtime)
target_compile_definitions(test_serial PRIVATE DRAFTLAB_MSI_SIM="$<TARGET_FILE:msi-sim>")
add_dependencies(test_serial draftlab msi-sim)
