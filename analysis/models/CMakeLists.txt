# The ASABE D497 parameters live in one data file; it is compiled in so the library needs no
# data path at run time, and editing it re-runs the configure step.
set(asabe_csv ${PROJECT_SOURCE_DIR}/data/models/asabe_d497_table1.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${asabe_csv})
file(READ ${asabe_csv} DRAFTLAB_ASABE_CSV)
configure_file(src/asabe_table_data.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/asabe_table_data.inc @ONLY)

draftlab_library(models
  SOURCES src/soil_mechanics.cpp src/mckyes_ali.cpp src/godwin_odogherty.cpp src/asabe_d497.cpp
          src/registry.cpp src/predict_table.cpp src/soil_file.cpp
  DEPS draftlab::core)
target_include_directories(draftlab_models PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
