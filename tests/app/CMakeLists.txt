draftlab_test(app SOURCES cli_test.cpp run_process.cpp DEPS draftlab::core)
add_dependencies(test_app draftlab)
