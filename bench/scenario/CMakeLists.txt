# The cost of the DEM scenarios: times a measured fraction of the work at a fidelity preset and
# extrapolates the 24-treatment study (printed as an extrapolation, with what was measured).
if(DRAFTLAB_SCENARIO_SIM AND TARGET draftlab::dem)
  add_executable(scenario_cost scenario_cost.cpp)
  target_link_libraries(scenario_cost PRIVATE draftlab::scenario draftlab_warnings)
endif()

# One point of the convergence study (draft against particle size, bin length and width);
# bench/scenario/convergence.sh runs the grid. Built wherever the scenario library has its
# simulations: with the engine, unless they are switched off (DRAFTLAB_SCENARIO_SIM=OFF).
if(TARGET draftlab::dem AND NOT (DEFINED DRAFTLAB_SCENARIO_SIM AND NOT DRAFTLAB_SCENARIO_SIM))
  add_executable(scenario_convergence scenario_convergence.cpp)
  target_link_libraries(scenario_convergence PRIVATE draftlab::scenario draftlab_warnings)
endif()

# The thesis fidelity's cost, measured on a small bed of the thesis's particles and extrapolated
# to the 24-treatment study (labelled so).
if(TARGET draftlab::dem AND NOT (DEFINED DRAFTLAB_SCENARIO_SIM AND NOT DRAFTLAB_SCENARIO_SIM))
  add_executable(scenario_thesis_cost scenario_thesis_cost.cpp)
  target_link_libraries(scenario_thesis_cost PRIVATE draftlab::scenario draftlab_warnings)
endif()
