# The DEM kernel: contact laws against the Chung & Ooi (2011) oracles and closed forms, the
# many-sphere engine (cell list, periodic images, conservation, a poured bed, threads,
# checkpoint/restart, bed files), the walls (cylinder, moving planes, monitors), the repose
# workflow, and the `terra dem collide` / `bench` / `repose` command lines.
add_executable(terra_dem_tests test_dem_contact.cpp test_dem_batch.cpp test_dem_engine.cpp test_dem_walls.cpp test_dem_mesh.cpp test_repose.cpp test_bin.cpp
                               test_bevameter.cpp
                               $<TARGET_OBJECTS:terra_catch_main>)
target_link_libraries(terra_dem_tests PRIVATE terra_dem Catch2::Catch2 terra_warnings)
target_include_directories(terra_dem_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the batch kernel (src/dem/contact_batch.hpp)
# (each case takes seconds in Release; the timeout leaves room for the sanitizer build, several times slower)
# A test case's name must not hold ';': CMake splits the name there into names that match no case
# (--warn NoTests makes such an entry fail rather than pass without running).
catch_discover_tests(terra_dem_tests TEST_PREFIX "dem: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)

if(TARGET terra_cli)
  add_test(NAME "dem: collide cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_collide.py
                                           $<TARGET_FILE:terra_cli>)
  add_test(NAME "dem: bench cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_cli.py
                                         $<TARGET_FILE:terra_cli>)
  # The coarse repose at the seed's Table 2 levels 2, 4, 6 (the angle must rise), JSON, bad
  # options. Under the sanitizers (several times slower) one seed per level instead of two: the
  # same assertions on fewer runs.
  if(TERRA_SANITIZE)
    set(_repose_seeds 1)
  else()
    set(_repose_seeds 2)
  endif()
  add_test(NAME "dem: repose cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_repose_cli.py
                                          $<TARGET_FILE:terra_cli> ${_repose_seeds})
  set_tests_properties("dem: repose cli" PROPERTIES TIMEOUT 600)
  # The soil bin at the smoke scale: the tire STL, a 0 / 30 % slip sweep (the load carried, drawbar
  # pull rising), resume, a refused store, an STL tire, bad options.
  add_test(NAME "dem: bin cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_bin_cli.py $<TARGET_FILE:terra_cli>)
  set_tests_properties("dem: bin cli" PROPERTIES TIMEOUT 1200)
  # terra dem export / import --engine liggghts: the smoke bin and coarse repose decks written and
  # (LIGGGHTS on PATH, as CI installs it; else the test fails naming it) run for 200 steps; the
  # import of known monitor values; bad options and files.
  add_test(NAME "dem: liggghts export/import cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_liggghts_cli.py
                                                       $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties("dem: liggghts export/import cli" PROPERTIES TIMEOUT 600)
  # LIGGGHTS' rolling_friction cdt against the analytic stops terra's CdtRolling meets (two spheres
  # with fixed centres: the same spin, opposite spins, a torsional spin with torsionTorque on and
  # off; a sphere on a plane), within 1 %; fails naming LIGGGHTS when it is not on PATH.
  add_test(NAME "dem: liggghts rolling law, analytic stops" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_liggghts_rolling.py)
  set_tests_properties("dem: liggghts rolling law, analytic stops" PROPERTIES TIMEOUT 300)
  # A sweep killed (SIGKILL) at a random moment and resumed: nothing finished lost, the same answer.
  # Release only: it runs six smoke points (the sanitizer build runs the bin cli test above).
  if(NOT TERRA_SANITIZE)
    add_test(NAME "dem: sweep kill" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_kill.py
                                            $<TARGET_FILE:terra_cli>)
    set_tests_properties("dem: sweep kill" PROPERTIES TIMEOUT 1200)
  endif()
endif()
if(TARGET terra_cli)
  # terra dem bevameter --scale smoke: JSON, the soil file that terra solve reads, PNGs, bad options.
  add_test(NAME "dem: bevameter cli" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_bevameter_cli.py
                                             $<TARGET_FILE:terra_cli> ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties("dem: bevameter cli" PROPERTIES TIMEOUT 900)
  # The bevameter killed (SIGKILL) after its first stored run and resumed: no finished run lost or
  # rerun, the same soil; a damaged run file refused. Release only (the sanitizer build runs the
  # bevameter cli test above).
  if(NOT TERRA_SANITIZE)
    add_test(NAME "dem: bevameter kill" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_bevameter_kill.py
                                                $<TARGET_FILE:terra_cli>)
    set_tests_properties("dem: bevameter kill" PROPERTIES TIMEOUT 900)
  endif()
endif()
