draftlab_test(scenario
  SOURCES steady_state_test.cpp heap_angle_test.cpp tine_test.cpp factory_test.cpp cache_test.cpp
          optimiser_test.cpp calibration_file_test.cpp
  DEPS draftlab::scenario)
