draftlab_test(replay SOURCES end_to_end_test.cpp bad_input_test.cpp field_input_test.cpp long_time_test.cpp
  DEPS draftlab::replay draftlab::runs draftlab::store draftlab::core draftlab_testing)
target_compile_definitions(test_replay PRIVATE MSI_SIM_EXE="$<TARGET_FILE:msi-sim>")
add_dependencies(test_replay draftlab msi-sim)
