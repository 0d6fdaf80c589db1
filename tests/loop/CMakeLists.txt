draftlab_test(loop SOURCES loop_test.cpp DEPS draftlab::loop draftlab::core)
