file(GLOB draftlab_cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(draftlab main.cpp command.cpp commands.cpp model_catalogue.cpp progress.cpp ranks.cpp ${draftlab_cmd_sources})
# No source path is compiled in: the study's data are found beside the executable (command.hpp).
target_compile_definitions(draftlab PRIVATE DRAFTLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(draftlab PRIVATE draftlab::core Qt6::Core draftlab_warnings)
# Each library the command line uses, one line each.
target_link_libraries(draftlab PRIVATE draftlab::serial)
target_link_libraries(draftlab PRIVATE draftlab::stats)
target_link_libraries(draftlab PRIVATE draftlab::models)
target_link_libraries(draftlab PRIVATE draftlab::plan draftlab::replay draftlab::runs draftlab::store)
target_link_libraries(draftlab PRIVATE draftlab::compare draftlab::report)
target_link_libraries(draftlab PRIVATE draftlab::loop draftlab::study)
target_link_libraries(draftlab PRIVATE draftlab::dem_bed)
target_link_libraries(draftlab PRIVATE draftlab::scenario)
# With -DDRAFTLAB_MPI=ON, dist carries its MPI part (dist/CMakeLists.txt).
target_link_libraries(draftlab PRIVATE draftlab::dist)

# The build tree mirrors the install layout (bin/ -> ../share/draftlab/thesis), so the binary
# finds its data the same way in both.
include(GNUInstallDirs)
file(GLOB draftlab_thesis_data CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/thesis/*)
foreach(f ${draftlab_thesis_data})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${PROJECT_BINARY_DIR}/share/draftlab/thesis/${n} COPYONLY)
endforeach()

# The manual page and the bash completion, from the binary's own command table.
set(draftlab_man ${PROJECT_BINARY_DIR}/share/man/man1/draftlab.1)
add_custom_command(OUTPUT ${draftlab_man}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/man/man1
  COMMAND $<TARGET_FILE:draftlab> --man > ${draftlab_man}
  DEPENDS draftlab VERBATIM)
add_custom_target(draftlab_man ALL DEPENDS ${draftlab_man})

install(TARGETS draftlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET msi-sim)
  install(TARGETS msi-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES ${draftlab_thesis_data} DESTINATION ${CMAKE_INSTALL_DATADIR}/draftlab/thesis)
install(FILES ${draftlab_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/draftlab.bash-completion
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME draftlab)
