# Helpers shared by the end-to-end tests: run a binary (to its end, or in the background) and capture its
# output; scratch files in the build tree.
add_library(draftlab_testing STATIC run_process.cpp child.cpp scratch.cpp)
target_include_directories(draftlab_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(draftlab_testing PRIVATE DRAFTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(draftlab_testing PRIVATE draftlab_warnings)
