draftlab_library(compare
  SOURCES src/compare.cpp src/figures.cpp src/statistics.cpp src/traces.cpp src/report_page.cpp
  DEPS draftlab::core draftlab::report draftlab::stats draftlab::store draftlab::runs)
