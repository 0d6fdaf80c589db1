draftlab_test(dem
  SOURCES
    support.cpp
    contact_test.cpp
    cohesion_test.cpp
    jkr_solve_test.cpp
    eepa_test.cpp
    scaling_test.cpp
    wall_interaction_test.cpp
    friction_test.cpp
    friction_history_test.cpp
    clump_test.cpp
    geometry_test.cpp
    system_test.cpp
  DEPS draftlab::dem draftlab_testing
  # The machine running the suite is usually shared: passive OpenMP threads do not spin against
  # the other jobs (the results do not depend on it; only the wall time does).
  PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
