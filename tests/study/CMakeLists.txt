draftlab_test(study SOURCES study_test.cpp DEPS draftlab::study draftlab::core)
