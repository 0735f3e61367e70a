# Timed drivers and Google Benchmark suites (not tests): see docs/performance.md.
add_executable(gouge_bench_dem dem_throughput.cpp)
target_link_libraries(gouge_bench_dem PRIVATE gouge_dem gouge_warnings)

add_executable(gouge_bench_kernels dem_kernels.cpp)
target_link_libraries(gouge_bench_kernels PRIVATE gouge_dem benchmark::benchmark gouge_warnings)
add_executable(gouge_bench_cg cg_throughput.cpp)
target_link_libraries(gouge_bench_cg PRIVATE gouge_homogenization gouge_warnings)
add_executable(gouge_bench_rebuild_rules rebuild_rules.cpp)
target_link_libraries(gouge_bench_rebuild_rules PRIVATE gouge_dem gouge_warnings)
