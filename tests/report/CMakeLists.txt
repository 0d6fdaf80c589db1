draftlab_test(report SOURCES plot_test.cpp chromium_test.cpp number_test.cpp
  DEPS draftlab::report draftlab_testing Qt6::Svg)
# The Chromium test opens the report that `draftlab compare` writes.
add_dependencies(test_report draftlab)
