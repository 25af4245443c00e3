# Benchmarks of shared infrastructure (service benchmarks live beside their service).
swap_add_bench(NAME dds SOURCES dds_bench.cpp LIBS swap::dds)
