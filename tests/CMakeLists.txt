find_package(Catch2 2 REQUIRED)
find_package(Boost 1.74 REQUIRED)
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
  $<TARGET_OBJECTS:terra_catch_main>)
target_link_libraries(terra_tests PRIVATE terra_model terra_autodiff terra_reference terra_io terra_diagnose
                                          Catch2::Catch2 fmt::fmt Boost::boost)
target_compile_definitions(terra_tests PRIVATE TERRA_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                                               TERRA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
catch_discover_tests(terra_tests TEST_PREFIX "unit: " PROPERTIES TIMEOUT 600)

# The command line's contract (MODEL.md §10), and the independent reference cases of ../shared.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET terra_cli)
  add_test(NAME "cli: contract" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
                                        $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/models)
  add_test(NAME "cli: reference cases (shared/checks/model_cases.py)"
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/../shared/checks/model_cases.py
                   --terra $<TARGET_FILE:terra_cli>)
  set_tests_properties("cli: reference cases (shared/checks/model_cases.py)" PROPERTIES PASS_REGULAR_EXPRESSION
                                                                                     " 0 failed")
  add_test(NAME "cli: launch" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_launch.py
                               $<TARGET_FILE:terra_cli>)
  add_test(NAME "cli: compare" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_compare.py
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
