# terra_bench: Google Benchmark timings of the fast solve (warm, cold, sweep) against the GSL
# reference path, with an accuracy check at startup. Built with -DTERRA_BUILD_BENCH=ON (default);
# lands at ${PROJECT_BINARY_DIR}/terra_bench. Debian: libbenchmark-dev.
find_package(benchmark REQUIRED)

add_executable(terra_bench terra_bench.cpp)
target_link_libraries(terra_bench PRIVATE terra_model terra_reference terra_io terra_diagnose terra_dynamics benchmark::benchmark
                                          terra_warnings)
target_compile_definitions(terra_bench PRIVATE TERRA_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set_target_properties(terra_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
