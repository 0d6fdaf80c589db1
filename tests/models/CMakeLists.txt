draftlab_test(models
  SOURCES mckyes_ali_test.cpp godwin_odogherty_test.cpp asabe_d497_test.cpp predict_table_test.cpp
          soil_file_test.cpp predict_cli_test.cpp
  DEPS draftlab::models draftlab_testing)
add_dependencies(test_models draftlab)
