draftlab_test(firmware SOURCES faults_test.cpp profile_test.cpp pty_link_test.cpp
  DEPS draftlab::firmware draftlab::msi draftlab::serial draftlab::core draftlab_testing)
target_compile_definitions(test_firmware PRIVATE MSI_SIM_EXE="$<TARGET_FILE:msi-sim>")
add_dependencies(test_firmware msi-sim)
