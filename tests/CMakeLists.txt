# draftlab_test(NAME SOURCES... DEPS ...): one GoogleTest binary per library folder.
function(draftlab_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock draftlab_warnings)
  target_compile_definitions(test_${name} PRIVATE
    DRAFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DRAFTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}"
    DRAFTLAB_EXE="$<TARGET_FILE:draftlab>")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${ARG_PROPERTIES})
endfunction()

add_subdirectory(support)
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT d MATCHES "/support$")
    add_subdirectory(${d})
  endif()
endforeach()
