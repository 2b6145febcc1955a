# Fuzz targets for the file readers (README.md here). Each fuzz_<target>.cpp defines
# LLVMFuzzerTestOneInput; it is built
#  - with TERRA_FUZZ (clang): as a libFuzzer binary terra_fuzz_<target> (tests/fuzz/run.sh);
#  - with TERRA_BUILD_TESTS (any compiler): into terra_fuzz_regress_<target>, which runs it on
#    regressions/<target>/ and the seed corpus, registered in ctest as "fuzz: <target>".
# Each target compiles only the reader it fuzzes (its source file), not the whole library (and
# terra::runtime, for the writers beside the readers).

set(_src ${PROJECT_SOURCE_DIR}/src)
set(TERRA_FUZZ_TARGETS model_toml diagnose_csv diagnose_batch rsm_runs calibrate_store sweep_csv bevameter_csv runtime_store)
if(TERRA_BUILD_DEM)
  list(APPEND TERRA_FUZZ_TARGETS dem_lammps dem_checkpoint dem_stl dem_point_store dem_bevameter_run dem_liggghts_monitor)
endif()

# The readers, one object library each (built once for both kinds of binary).
add_library(terra_fuzz_read_diagnose OBJECT ${_src}/diagnose/data.cpp)
target_link_libraries(terra_fuzz_read_diagnose PUBLIC terra_model fmt::fmt PRIVATE terra_warnings)
add_library(terra_fuzz_read_runs OBJECT ${_src}/calibrate/runs.cpp)
target_link_libraries(terra_fuzz_read_runs PUBLIC terra_model Eigen3::Eigen fmt::fmt PRIVATE terra_warnings)
add_library(terra_fuzz_read_store OBJECT ${_src}/calibrate/store.cpp)
target_link_libraries(terra_fuzz_read_store PUBLIC terra_model terra_runtime fmt::fmt nlohmann_json::nlohmann_json PRIVATE terra_warnings)
target_include_directories(terra_fuzz_read_store PRIVATE ${_src})  # common/json.hpp
if(TERRA_BUILD_DEM)
  add_library(terra_fuzz_read_lammps OBJECT ${_src}/dem/bed_io.cpp)
  target_link_libraries(terra_fuzz_read_lammps PUBLIC terra_model terra_runtime fmt::fmt PRIVATE terra_warnings)
  add_library(terra_fuzz_read_points OBJECT ${_src}/dem/point_store.cpp)
  target_link_libraries(terra_fuzz_read_points PUBLIC terra_model terra_runtime fmt::fmt PRIVATE terra_warnings)
endif()
add_library(terra_fuzz_read_batch INTERFACE)  # src/common/batch_header.hpp is header-only (with the result store's reader)
target_link_libraries(terra_fuzz_read_batch INTERFACE terra_runtime fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(terra_fuzz_read_batch INTERFACE ${_src})
add_library(terra_fuzz_read_sweep OBJECT ${_src}/io/sweep_csv.cpp)
target_link_libraries(terra_fuzz_read_sweep PUBLIC terra_model fmt::fmt PRIVATE terra_warnings)

set(_libs_model_toml terra_io)
set(_libs_diagnose_csv terra_fuzz_read_diagnose)
set(_libs_rsm_runs terra_fuzz_read_runs)
set(_libs_calibrate_store terra_fuzz_read_store)
set(_libs_dem_lammps terra_fuzz_read_lammps)
set(_libs_dem_checkpoint terra_dem)
set(_libs_dem_stl terra_dem)
set(_libs_diagnose_batch terra_fuzz_read_batch)
set(_libs_sweep_csv terra_fuzz_read_sweep)
set(_libs_bevameter_csv terra_bevameter)  # the readers beside the fits (src/bevameter/data.cpp)
set(_libs_runtime_store terra_runtime)  # the result store's reader (src/runtime/store.cpp)
set(_libs_dem_point_store terra_fuzz_read_points)
set(_libs_dem_bevameter_run terra_dem)
set(_libs_dem_liggghts_monitor terra_dem)

# One binary (libFuzzer or regression driver) for a target.
function(terra_fuzz_binary name target)
  add_executable(${name} fuzz_${target}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE ${_libs_${target}} terra_model terra_warnings)
endfunction()

if(TERRA_FUZZ)
  add_custom_target(terra_fuzz_all)
  foreach(t IN LISTS TERRA_FUZZ_TARGETS)
    terra_fuzz_binary(terra_fuzz_${t} ${t})
    target_link_options(terra_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(terra_fuzz_all terra_fuzz_${t})
  endforeach()
endif()

# The seeds no repository file provides, written by the writers: run stores, and checkpoints (a
# binary of its own, so that only the checkpoint target needs the DEM library built).
add_executable(terra_fuzz_seeds make_seeds.cpp)
target_link_libraries(terra_fuzz_seeds PRIVATE terra_fuzz_read_store terra_model terra_warnings)
set(_seed_binaries $<TARGET_FILE:terra_fuzz_seeds>)
if(TERRA_BUILD_DEM)
  add_executable(terra_fuzz_seeds_dem make_seeds.cpp)
  target_link_libraries(terra_fuzz_seeds_dem PRIVATE terra_dem terra_warnings)
  target_compile_definitions(terra_fuzz_seeds_dem PRIVATE TERRA_FUZZ_DEM)
  list(APPEND _seed_binaries $<TARGET_FILE:terra_fuzz_seeds_dem>)
endif()
if(TERRA_FUZZ)
  add_dependencies(terra_fuzz_all terra_fuzz_seeds)
  if(TERRA_BUILD_DEM)
    add_dependencies(terra_fuzz_all terra_fuzz_seeds_dem)
  endif()
endif()

if(TERRA_BUILD_TESTS)
  set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
  add_test(NAME "fuzz: seed corpus" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seeds.sh ${_corpus} ${_seed_binaries})
  set_tests_properties("fuzz: seed corpus" PROPERTIES FIXTURES_SETUP terra_fuzz_corpus)
  foreach(t IN LISTS TERRA_FUZZ_TARGETS)
    terra_fuzz_binary(terra_fuzz_regress_${t} ${t} regression_main.cpp)
    add_test(NAME "fuzz: ${t} (regressions and seeds)"
             COMMAND terra_fuzz_regress_${t} --max-seconds 10 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t} ${_corpus}/${t})
    set_tests_properties("fuzz: ${t} (regressions and seeds)" PROPERTIES FIXTURES_REQUIRED terra_fuzz_corpus TIMEOUT 300)
  endforeach()
endif()
