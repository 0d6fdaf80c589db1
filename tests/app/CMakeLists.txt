draftlab_test(app SOURCES cli_test.cpp model_catalogue_test.cpp field_day_test.cpp store_open_test.cpp
  DEPS draftlab::core draftlab_testing)
target_compile_definitions(test_app PRIVATE MSI_SIM_EXE="$<TARGET_FILE:msi-sim>" CMAKE_COMMAND="${CMAKE_COMMAND}")
add_dependencies(test_app draftlab msi-sim draftlab_man)
# The progress display is app/'s own; its text is tested without running a simulation.
draftlab_test(app_progress SOURCES progress_test.cpp ${PROJECT_SOURCE_DIR}/app/progress.cpp DEPS draftlab::scenario draftlab::core)
target_include_directories(test_app_progress PRIVATE ${PROJECT_SOURCE_DIR}/app)
