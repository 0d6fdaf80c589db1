draftlab_test(compare SOURCES compare_test.cpp statistics_test.cpp traces_test.cpp DEPS draftlab::compare draftlab::store draftlab_testing Qt6::Gui)
add_dependencies(test_compare draftlab)
