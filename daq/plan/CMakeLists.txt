draftlab_library(plan SOURCES src/plan.cpp src/sheet.cpp src/walker.cpp DEPS draftlab::core)
