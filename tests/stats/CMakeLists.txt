draftlab_test(stats
  SOURCES reference_csv.cpp thesis_test.cpp normality_test.cpp glm_test.cpp regression_test.cpp
          r_reference_test.cpp cli_stats_test.cpp replicate_noise_test.cpp
  DEPS draftlab::stats draftlab_testing Qt6::Core)
add_dependencies(test_stats draftlab)
