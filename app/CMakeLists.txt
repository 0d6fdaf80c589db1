file(GLOB draftlab_cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(draftlab main.cpp command.cpp commands.cpp model_catalogue.cpp ${draftlab_cmd_sources})
target_compile_definitions(draftlab PRIVATE DRAFTLAB_VERSION="${PROJECT_VERSION}"
  DRAFTLAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data/thesis")
target_link_libraries(draftlab PRIVATE draftlab::core Qt6::Core draftlab_warnings)
# Each library the command line uses, one line each.
target_link_libraries(draftlab PRIVATE draftlab::serial)
target_link_libraries(draftlab PRIVATE draftlab::stats)
target_link_libraries(draftlab PRIVATE draftlab::models)
target_link_libraries(draftlab PRIVATE draftlab::plan draftlab::replay draftlab::runs draftlab::store)
target_link_libraries(draftlab PRIVATE draftlab::compare draftlab::report)
target_link_libraries(draftlab PRIVATE draftlab::loop)
target_link_libraries(draftlab PRIVATE draftlab::dem_bed)
target_link_libraries(draftlab PRIVATE draftlab::scenario)
