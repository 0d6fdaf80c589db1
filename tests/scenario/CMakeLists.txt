draftlab_test(scenario
  SOURCES steady_state_test.cpp heap_angle_test.cpp tine_test.cpp factory_test.cpp cache_test.cpp
          optimiser_test.cpp calibration_file_test.cpp model_source_id_test.cpp pass_plan_test.cpp
          soil_lab_test.cpp
  DEPS draftlab::scenario draftlab_testing)
target_compile_definitions(test_scenario PRIVATE DRAFTLAB_CMAKE="${CMAKE_COMMAND}")
# The simulations at `fast` fidelity. They share one bed checkpoint and use both cores, so they
# run one at a time and never beside the real-time logging tests (tests/serial), which hold the
# same lock.
draftlab_test(scenario_sim
  SOURCES repose_sim_test.cpp soil_bin_sim_test.cpp cli_dem_sim_test.cpp loop_on_dem_sim_test.cpp
  DEPS draftlab::scenario draftlab_testing Qt6::Core
  PROPERTIES RESOURCE_LOCK dem_bed_or_realtime ENVIRONMENT OMP_WAIT_POLICY=passive)
# The command line: bad input exits 2 before any simulation starts.
draftlab_test(cli_dem
  SOURCES cli_dem_test.cpp cli_soil_lab_test.cpp
  DEPS draftlab_testing)
# The virtual soil lab (the platen bed; calibrate soil against soiltest) on small samples of
# `fast` particles: seconds of CPU each, one at a time with the other simulations.
draftlab_test(soil_lab_sim
  SOURCES platen_bed_sim_test.cpp cli_soil_lab_sim_test.cpp soil_lab_strength_sim_test.cpp
  DEPS draftlab::scenario draftlab_testing
  PROPERTIES RESOURCE_LOCK dem_bed_or_realtime ENVIRONMENT OMP_WAIT_POLICY=passive)
