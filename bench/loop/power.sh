#!/bin/sh
# The loop's power table: the smallest effect of each kind it names, by simulation on the
# wedge test model (tests/loop/synthetic.hpp) at sigma 0.02 kN/cm with two 8 sigma outliers,
# 160 runs, three noise draws per size. Usage: bench/loop/power.sh BUILD_DIR > power.csv
set -eu
"${1:-build}/tests/loop/test_loop" --gtest_also_run_disabled_tests --gtest_filter='LoopPower.*' | grep -E '^[a-z_]+,|^effect,'
