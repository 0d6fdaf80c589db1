# libFuzzer target for the MSI parser, built with clang when it is present (the project itself
# builds with g++), and run for a bounded time as part of the suite.
find_program(DRAFTLAB_CLANGXX NAMES clang++ clang++-14)
if(NOT DRAFTLAB_CLANGXX)
  message(STATUS "clang++ not found: the MSI parser fuzzer is not built")
  return()
endif()
set(msi_dir ${PROJECT_SOURCE_DIR}/daq/msi)
set(fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/msi_fuzz.cpp ${msi_dir}/src/parser.cpp ${msi_dir}/src/formats.cpp)
file(GLOB fuzz_headers ${msi_dir}/include/draftlab/msi/*.hpp)
set(fuzz_exe ${CMAKE_CURRENT_BINARY_DIR}/msi_fuzz_clang)
add_custom_command(OUTPUT ${fuzz_exe}
  COMMAND ${DRAFTLAB_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -Wall -Wextra -Werror -I${msi_dir}/include -I${PROJECT_SOURCE_DIR}/core/include ${fuzz_sources} -o ${fuzz_exe}
  DEPENDS ${fuzz_sources} ${fuzz_headers}
  COMMENT "Building the MSI parser fuzzer with clang")
add_custom_target(draftlab_msi_fuzz ALL DEPENDS ${fuzz_exe})
# New inputs go to a scratch corpus in the build tree; the committed seeds are read only.
add_test(NAME MsiParserFuzz.NoCrashAndNoReadingFromALineTheFormatRejects
  COMMAND sh -c "mkdir -p corpus && exec '${fuzz_exe}' -max_total_time=20 -seed=1 -timeout=5 -print_final_stats=1 corpus '${CMAKE_CURRENT_SOURCE_DIR}/corpus'"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(MsiParserFuzz.NoCrashAndNoReadingFromALineTheFormatRejects PROPERTIES TIMEOUT 120 LABELS fuzz)
