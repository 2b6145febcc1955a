find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(terra_catch_main OBJECT unit/catch_main.cpp)
target_link_libraries(terra_catch_main PUBLIC Catch2::Catch2)

add_executable(terra_tests
  unit/test_quadrature.cpp
  unit/test_model.cpp
  unit/test_solve.cpp
  unit/test_reference.cpp
  unit/test_autodiff.cpp
  unit/test_model_file.cpp
  unit/test_diagnose.cpp
  unit/test_dynamics.cpp
  unit/test_domain.cpp
  unit/test_runtime.cpp
  unit/test_store.cpp
  unit/test_bevameter_fit.cpp
  unit/test_json.cpp
  unit/test_braking.cpp
  $<TARGET_OBJECTS:terra_catch_main>)
target_link_libraries(terra_tests PRIVATE terra_model terra_autodiff terra_reference terra_io terra_diagnose terra_runtime terra_bevameter
                                          terra_dynamics Catch2::Catch2 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(terra_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # common/json.hpp
target_compile_definitions(terra_tests PRIVATE TERRA_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# --warn NoTests: a ctest entry whose name matches no test case fails instead of passing empty
# (a case name holding ';' is split by CMake into names that match nothing).
catch_discover_tests(terra_tests TEST_PREFIX "unit: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)

# The command line's contract (models/MODEL.md §10), and the independent reference cases
# (tests/reference: the repository's copy of the cases and its own checker).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET terra_cli)
  add_test(NAME "cli: contract" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
                                        $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/models)
  # Passes on the checker's exit status alone (0: every one of the >= 80 cases within tolerance).
  add_test(NAME "reference: model cases" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_model_cases.py
                                                 $<TARGET_FILE:terra_cli> --min-cases 80)
  # The braked wheel to the lock and the wheel spinning in place, both slip conventions (make_braked_cases.py).
  add_test(NAME "reference: braked-wheel cases" COMMAND Python3::Interpreter
                ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_model_cases.py $<TARGET_FILE:terra_cli>
                --cases ${CMAKE_CURRENT_SOURCE_DIR}/reference/braked_cases.csv --min-cases 39)
  # An extra check where the project sits beside a ../shared with its own checker of the same
  # cases: that checker must pass too, on a CSV equal to the repository's copy. Registered only
  # where it exists (said at configure time), never counted as passed when it is absent.
  set(_shared_checker ${PROJECT_SOURCE_DIR}/../shared/checks/model_cases.py)
  if(EXISTS ${_shared_checker})
    add_test(NAME "reference: model cases (../shared/checks/model_cases.py)"
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_model_cases.py
                     $<TARGET_FILE:terra_cli> --min-cases 80 --external ${_shared_checker}
                     --compare-cases ${CMAKE_CURRENT_SOURCE_DIR}/reference/model_cases.csv)
    message(STATUS "terra: ${_shared_checker} found: ctest also runs it (an extra check)")
  else()
    message(STATUS "terra: no ../shared/checks/model_cases.py beside the source: its extra check is not "
                   "registered (the repository's reference cases still run)")
  endif()
  add_test(NAME "cli: launch" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_launch.py
                               $<TARGET_FILE:terra_cli>)
  add_test(NAME "cli: brake" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_brake.py
                             $<TARGET_FILE:terra_cli>)
  add_test(NAME "cli: compare" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_compare.py
                                $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/models)
  # terra bevameter fit: synthetic bevameter CSVs fitted back, the soil file read by terra solve, bad input.
  add_test(NAME "cli: bevameter fit" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bevameter_fit.py
                                      $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/models)
  # The README's error catalogue: each row's reproducer gives its exit status and message.
  add_test(NAME "cli: error catalogue" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_errors.py
                                        $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/README.md
                                        ${PROJECT_SOURCE_DIR}/include/terra/core/error.hpp)
  # The issue's acceptance: hidden effects named, false alarms, the gap halved, the time.
  add_test(NAME "diagnose: synthetic study" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/diagnose/study.py
                                                    $<TARGET_FILE:terra_cli>)
  set_tests_properties("diagnose: synthetic study" PROPERTIES TIMEOUT 1800)
  # Single-wheel tests of the common published kind: 6 points, one load, no sigma (issue 14).
  add_test(NAME "diagnose: real-like sets" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/diagnose/real_like.py
                                                  $<TARGET_FILE:terra_cli>)
  set_tests_properties("diagnose: real-like sets" PROPERTIES TIMEOUT 900)
  # Rig tests from the locked wheel to 0.9: the CMU smooth wheel's published means and synthetic rigs
  # with repeats and a measured load per trial (issue 30's acceptance on a rig test).
  add_test(NAME "diagnose: rig tests from the lock to drive" COMMAND Python3::Interpreter
                ${CMAKE_CURRENT_SOURCE_DIR}/diagnose/rig_test.py $<TARGET_FILE:terra_cli>)
  set_tests_properties("diagnose: rig tests from the lock to drive" PROPERTIES TIMEOUT 900)
  # Issue 30's acceptance on the calibrated DEM sweeps (validation/dem/bin/calibrated), both tires.
  add_test(NAME "diagnose: the calibrated DEM sweeps" COMMAND Python3::Interpreter
                ${CMAKE_CURRENT_SOURCE_DIR}/diagnose/dem_sweeps.py $<TARGET_FILE:terra_cli>)
  # diagnose --batch over many files killed (SIGKILL) at random moments and resumed.
  add_test(NAME "diagnose: batch kill" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/diagnose/test_diagnose_kill.py
                                               $<TARGET_FILE:terra_cli>)
  set_tests_properties("diagnose: batch kill" PROPERTIES TIMEOUT 900)
endif()

# find_package(terra) after install: a tiny consumer project built against the installed tree.
add_test(NAME "install: consumer project" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh
                                                  ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer)

if(TERRA_BUILD_DEM)
  add_subdirectory(dem)
endif()
add_subdirectory(calibrate)
add_subdirectory(fuzz)
