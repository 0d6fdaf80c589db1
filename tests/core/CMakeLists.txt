draftlab_test(core SOURCES units_test.cpp treatment_test.cpp csv_test.cpp time_test.cpp file_test.cpp median_test.cpp json_test.cpp DEPS draftlab::core)
