# terra_bench: Google Benchmark timings of the fast solve (warm, cold, sweep) against the GSL
# reference path, with an accuracy check at startup. Built with -DTERRA_BUILD_BENCH=ON (default);
# lands at ${PROJECT_BINARY_DIR}/terra_bench. Debian: libbenchmark-dev.
find_package(benchmark REQUIRED)

add_executable(terra_bench terra_bench.cpp)
target_link_libraries(terra_bench PRIVATE terra_model terra_reference terra_io terra_diagnose terra_dynamics benchmark::benchmark
                                          terra_warnings)
target_compile_definitions(terra_bench PRIVATE TERRA_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set_target_properties(terra_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The DEM engine's contacts in batches against one by one (BM_dem_bed_*), where the DEM kernel is built.
if(TARGET terra_dem)
  target_link_libraries(terra_bench PRIVATE terra_dem)
  target_compile_definitions(terra_bench PRIVATE TERRA_BENCH_DEM_DATA="${PROJECT_SOURCE_DIR}/validation/dem/bench/settled.data")
endif()
