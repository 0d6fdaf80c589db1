# The MSI emulator as a library (profile -> truth -> byte stream -> sink), reused by the live
# logger's pty tests, and the msi-sim program on top of it.
draftlab_library(firmware
  SOURCES src/profile.cpp src/generate.cpp src/sink.cpp src/capture.cpp src/pty.cpp
  DEPS draftlab::msi draftlab::core Qt6::Core)
add_executable(msi-sim src/main.cpp)
target_link_libraries(msi-sim PRIVATE draftlab::firmware draftlab_warnings)
# openpty: in glibc itself since 2.34; libutil still provides it on older systems.
target_link_libraries(draftlab_firmware PRIVATE util)
