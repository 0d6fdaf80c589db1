draftlab_test(loop SOURCES loop_test.cpp cli_test.cpp DEPS draftlab::loop draftlab::core draftlab_testing Qt6::Core)
add_dependencies(test_loop draftlab)
