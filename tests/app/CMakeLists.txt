draftlab_test(app SOURCES cli_test.cpp model_catalogue_test.cpp field_day_test.cpp DEPS draftlab::core draftlab_testing)
add_dependencies(test_app draftlab)
