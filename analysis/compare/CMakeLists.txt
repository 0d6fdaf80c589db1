draftlab_library(compare
  SOURCES src/compare.cpp src/figures.cpp src/statistics.cpp src/report_page.cpp
  DEPS draftlab::core draftlab::report draftlab::stats)
