# The ASABE D497 parameters live in one data file; it is compiled in so the library needs no
# data path at run time, and editing it re-runs the configure step.
set(asabe_csv ${PROJECT_SOURCE_DIR}/data/models/asabe_d497_table1.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${asabe_csv})
file(READ ${asabe_csv} DRAFTLAB_ASABE_CSV)
configure_file(src/asabe_table_data.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/asabe_table_data.inc @ONLY)

# Every source in src/ (a new model is its own .cpp there and a row in registry.cpp).
file(GLOB draftlab_models_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
draftlab_library(models SOURCES ${draftlab_models_sources} DEPS draftlab::core)
target_include_directories(draftlab_models PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
