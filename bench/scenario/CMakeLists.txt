# The cost of the DEM scenarios: times a measured fraction of the work at a fidelity preset and
# extrapolates the 24-treatment study (printed as an extrapolation, with what was measured).
if(DRAFTLAB_SCENARIO_SIM AND TARGET draftlab::dem)
  add_executable(scenario_cost scenario_cost.cpp)
  target_link_libraries(scenario_cost PRIVATE draftlab::scenario draftlab_warnings)
endif()
