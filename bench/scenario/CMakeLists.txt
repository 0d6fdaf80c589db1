# One program per probe, NAME.cpp, on the scenario library (and any further libraries named).
function(draftlab_bench_probe name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE draftlab::scenario ${ARGN} draftlab_warnings)
endfunction()

# The cost of the DEM scenarios: times a measured fraction of the work at a fidelity preset and
# extrapolates the 24-treatment study (printed as an extrapolation, with what was measured).
draftlab_bench_probe(scenario_cost)

# One point of the convergence study (draft against particle size, bin length and width);
# bench/scenario/convergence.sh runs the grid. Under mpirun (the MPI build) its depths are shared
# among the ranks (dist).
draftlab_bench_probe(scenario_convergence draftlab::dist)

# The thesis fidelity's cost, measured on a small bed of the thesis's particles and extrapolated
# to the 24-treatment study (labelled so).
draftlab_bench_probe(scenario_thesis_cost)

# The angle-of-repose experiment for one contact set over several factory seeds: how repeatable
# one run's angle is (the calibration's resolution).
draftlab_bench_probe(repose_repeatability)

# Reads a repose run's ParaView frames back: the heap's surface against radius, the particles left
# in the tube's footprint, the fill's top over time (is the heap a heap or a standing column).
draftlab_bench_probe(repose_profile)

# Whether a bed of the thesis preset's particles comes to rest at a given time step (the preset's
# step: docs/studies/2026-12-12-thesis-repose-heap-and-time-step.md).
draftlab_bench_probe(settle_jitter)

# The soil's single contacts (a head-on pair, a rolling and a sliding sphere) against the time step
# at the steps the bin takes (docs/studies/2026-12-25-step-convergence.md).
draftlab_bench_probe(step_probe)

# The direct shear box's peak and residual strength against the step rule's fraction
# (docs/studies/2026-12-25-step-convergence.md).
draftlab_bench_probe(lab_step)

# A made bed's contacts per particle, stored Hertz energy and overlaps against the step rule's
# fraction (docs/studies/2026-12-25-step-convergence.md).
draftlab_bench_probe(bed_contacts)
