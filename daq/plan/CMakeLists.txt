draftlab_library(plan SOURCES src/plan.cpp DEPS draftlab::core)
