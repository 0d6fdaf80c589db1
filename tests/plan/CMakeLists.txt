draftlab_test(plan SOURCES plan_test.cpp walker_test.cpp sheet_test.cpp DEPS draftlab::plan draftlab::core draftlab_testing)
add_dependencies(test_plan draftlab)
