draftlab_test(core SOURCES units_test.cpp treatment_test.cpp csv_test.cpp DEPS draftlab::core)
