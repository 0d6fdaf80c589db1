draftlab_test(app SOURCES cli_test.cpp DEPS draftlab::core draftlab_testing)
add_dependencies(test_app draftlab msi-sim draftlab_man)
target_compile_definitions(test_app PRIVATE CMAKE_COMMAND="${CMAKE_COMMAND}")
