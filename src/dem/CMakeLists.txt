# terra::dem: the DEM kernel — contact laws (seed §3.1, EDEM Hertz–Mindlin no-slip with rolling
# friction), particle storage, contact history, velocity Verlet, single collisions, and the
# many-sphere engine (linked cells, periodic x/y, planes, cylinders, STL meshes, OpenMP force loop;
# engine.hpp), CSV monitors, the repose workflow.
add_library(terra_dem STATIC material.cpp integrator.cpp collision.cpp neighbor.cpp engine.cpp contact_batch.cpp contact_batch_avx2.cpp contact_batch_avx512.cpp contact_choice.cpp checkpoint.cpp bed_io.cpp fill.cpp
                             mesh.cpp monitor.cpp repose.cpp sand_bed.cpp bevameter.cpp bevameter_experiments.cpp tire.cpp bin.cpp sweep.cpp point_store.cpp
                             liggghts.cpp bench.cpp bin_report.cpp fields.cpp repose_report.cpp bevameter_report.cpp)
add_library(terra::dem ALIAS terra_dem)
set_target_properties(terra_dem PROPERTIES EXPORT_NAME dem POSITION_INDEPENDENT_CODE ON)
# Public headers: include/terra/dem/ (included as "terra/dem/contact.hpp"). src/common: header-only
# helpers shared inside the project (common/hash.hpp), used by the .cpp files only.
target_include_directories(terra_dem PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(terra_dem PUBLIC cxx_std_20)
target_link_libraries(terra_dem PUBLIC terra_model terra_io terra_runtime terra_bevameter PRIVATE fmt::fmt Eigen3::Eigen $<BUILD_INTERFACE:terra_warnings>)
# OpenMP for the engine's force loop (engine.cpp); without it the engine runs on one thread.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(terra_dem PUBLIC OpenMP::OpenMP_CXX)
  set(TERRA_EXPORT_OPENMP ON PARENT_SCOPE)  # terraConfig.cmake finds it for the installed terra::dem
endif()
# sqrt without the errno branch in the contact loop (results unchanged: only errno is not set).
set_source_files_properties(engine.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# AVX-512F has the fused multiply-add: no contraction, so that each lane rounds as the scalar law.
set_source_files_properties(contact_batch_avx512.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
