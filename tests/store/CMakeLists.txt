draftlab_test(store SOURCES store_test.cpp DEPS draftlab::store SQLite::SQLite3 draftlab_testing)
