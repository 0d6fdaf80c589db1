# The cost of the DEM scenarios: times a measured fraction of the work at a fidelity preset and
# extrapolates the 24-treatment study (printed as an extrapolation, with what was measured).
add_executable(scenario_cost scenario_cost.cpp)
target_link_libraries(scenario_cost PRIVATE draftlab::scenario draftlab_warnings)

# One point of the convergence study (draft against particle size, bin length and width);
# bench/scenario/convergence.sh runs the grid. Under mpirun (the MPI build) its depths are shared
# among the ranks (dist).
add_executable(scenario_convergence scenario_convergence.cpp)
target_link_libraries(scenario_convergence PRIVATE draftlab::scenario draftlab::dist draftlab_warnings)

# The thesis fidelity's cost, measured on a small bed of the thesis's particles and extrapolated
# to the 24-treatment study (labelled so).
add_executable(scenario_thesis_cost scenario_thesis_cost.cpp)
target_link_libraries(scenario_thesis_cost PRIVATE draftlab::scenario draftlab_warnings)

# The angle-of-repose experiment for one contact set over several factory seeds: how repeatable
# one run's angle is (the calibration's resolution).
add_executable(repose_repeatability repose_repeatability.cpp)
target_link_libraries(repose_repeatability PRIVATE draftlab::scenario draftlab_warnings)

# Reads a repose run's ParaView frames back: the heap's surface against radius, the particles left
# in the tube's footprint, the fill's top over time (is the heap a heap or a standing column).
add_executable(repose_profile repose_profile.cpp)
target_link_libraries(repose_profile PRIVATE draftlab::scenario draftlab_warnings)

# Whether a bed of the thesis preset's particles comes to rest at a given time step (the preset's
# step: docs/studies/2026-12-12-thesis-repose-heap-and-time-step.md).
add_executable(settle_jitter settle_jitter.cpp)
target_link_libraries(settle_jitter PRIVATE draftlab::scenario draftlab_warnings)

# The soil's single contacts (a head-on pair, a rolling and a sliding sphere) against the time step
# at the steps the bin takes (docs/studies/2026-12-25-step-convergence.md).
add_executable(step_probe step_probe.cpp)
target_link_libraries(step_probe PRIVATE draftlab::scenario draftlab_warnings)

# The direct shear box's peak and residual strength against the step rule's fraction
# (docs/studies/2026-12-25-step-convergence.md).
add_executable(lab_step lab_step.cpp)
target_link_libraries(lab_step PRIVATE draftlab::scenario draftlab_warnings)

# A made bed's contacts per particle, stored Hertz energy and overlaps against the step rule's
# fraction (docs/studies/2026-12-25-step-convergence.md).
add_executable(bed_contacts bed_contacts.cpp)
target_link_libraries(bed_contacts PRIVATE draftlab::scenario draftlab_warnings)
