draftlab_test(firmware SOURCES faults_test.cpp profile_test.cpp DEPS draftlab::firmware draftlab::msi draftlab::serial draftlab::core)
