# The benchmark bed (same bed and physics as the LIGGGHTS anchor in bench/dem/liggghts).
draftlab_library(dem_bed SOURCES src/bench_bed.cpp DEPS draftlab::dem)
