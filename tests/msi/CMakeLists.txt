draftlab_test(msi SOURCES parser_test.cpp formats_test.cpp DEPS draftlab::msi)
