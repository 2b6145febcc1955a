# terra::calibrate: the seed paper's Box–Behnken calibration (Tables 2, 3, 4, the equation, the optimum),
# the designs themselves, ANOVA identities and predicted R² against leave-one-out; the `terra rsm` CLI;
# the closed loop on analytic responses, its run store and resume (test_loop.cpp).
add_executable(terra_calibrate_tests test_calibrate.cpp test_loop.cpp $<TARGET_OBJECTS:terra_catch_main>)
target_link_libraries(terra_calibrate_tests PRIVATE terra_calibrate Catch2::Catch2 fmt::fmt terra_warnings)
target_compile_definitions(terra_calibrate_tests PRIVATE
  TERRA_SEED_TABLE3="${PROJECT_SOURCE_DIR}/validation/calibrate/seed_table3.csv")
catch_discover_tests(terra_calibrate_tests TEST_PREFIX "calibrate: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 120)

if(TARGET terra_cli)
  add_test(NAME "calibrate: rsm cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_rsm_cli.py
                                              $<TARGET_FILE:terra_cli>)
endif()

# The closed loop killed midway and resumed (issue 7 item 4's acceptance), by test_calibrate_kill.py with
# the same assertions in two configurations:
#  - the analytic stand-in (--response quadratic: the seed's Table 3 surface plus noise of the seed's pure
#    error, each run sleeping 50 ms so that there is something to interrupt): always, sanitizers included;
#  - the DEM's coarse repose test in a CI-sized plan (5 levels, BBD with 2 centre points, 2 verification
#    runs: 21 runs, twice): in Release builds with the DEM repose test (too slow under the sanitizers).
if(TARGET terra_cli)
  add_test(NAME "calibrate: closed loop killed and resumed (analytic response)"
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate_kill.py $<TARGET_FILE:terra_cli>
                   --response quadratic --delay 0.05 --levels 5 --center-points 2 --verify 2 --jobs 2)
  set_tests_properties("calibrate: closed loop killed and resumed (analytic response)" PROPERTIES TIMEOUT 300)
  if(TARGET terra_dem AND NOT TERRA_SANITIZE)
    get_target_property(_terra_dem_sources terra_dem SOURCES)
    list(FILTER _terra_dem_sources INCLUDE REGEX "(^|/)repose\\.cpp$")
    if(_terra_dem_sources)
      add_test(NAME "calibrate: DEM closed loop killed and resumed (coarse repose)"
               COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate_kill.py $<TARGET_FILE:terra_cli>
                       --coarse --levels 5 --center-points 2 --verify 2)
      set_tests_properties("calibrate: DEM closed loop killed and resumed (coarse repose)" PROPERTIES TIMEOUT 900)
    endif()
  endif()
endif()
