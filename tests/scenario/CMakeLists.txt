draftlab_test(scenario
  SOURCES steady_state_test.cpp heap_angle_test.cpp tine_test.cpp factory_test.cpp cache_test.cpp
          optimiser_test.cpp calibration_file_test.cpp
  DEPS draftlab::scenario)
# The simulations at `fast` fidelity, once the engine is in the tree. They share one bed
# checkpoint, so they run one at a time.
if(DRAFTLAB_SCENARIO_SIM AND TARGET draftlab::dem)
  draftlab_test(scenario_sim
    SOURCES repose_sim_test.cpp soil_bin_sim_test.cpp
    DEPS draftlab::scenario
    PROPERTIES RESOURCE_LOCK dem_bed ENVIRONMENT OMP_WAIT_POLICY=passive)
endif()
