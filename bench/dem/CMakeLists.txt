# The cost of the JKR normal law: the law alone over realistic overlaps and one cohesive repose
# heap, one thread (docs/studies/2026-12-22-jkr-solve.md).
add_executable(jkr_solve jkr_solve.cpp)
target_link_libraries(jkr_solve PRIVATE draftlab::scenario draftlab_warnings)
