draftlab_test(loop SOURCES loop_test.cpp cli_test.cpp end_to_end_test.cpp
  DEPS draftlab::loop draftlab::models draftlab::core draftlab_testing Qt6::Core)
target_compile_definitions(test_loop PRIVATE MSI_SIM_EXE="$<TARGET_FILE:msi-sim>")
add_dependencies(test_loop draftlab msi-sim)
