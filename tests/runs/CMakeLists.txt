draftlab_test(runs SOURCES robust_test.cpp summary_test.cpp excluded_test.cpp DEPS draftlab::runs draftlab::store draftlab::core draftlab_testing)
