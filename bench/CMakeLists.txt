# Each library's benchmark adds itself here when it exists.
file(GLOB bench_cmake ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(f ${bench_cmake})
  get_filename_component(d ${f} DIRECTORY)
  add_subdirectory(${d})
endforeach()
