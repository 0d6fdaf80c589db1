draftlab_library(report
  SOURCES src/plot.cpp src/gui.cpp src/html.cpp src/number.cpp
  DEPS Qt6::Gui
  PRIVATE_DEPS Qt6::Svg draftlab::core)
