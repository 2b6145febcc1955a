# terra::calibrate: experimental designs (steepest ascent, Box–Behnken, central composite, factorial),
# the quadratic response surface with its Design-Expert style ANOVA, desirability optimisation, and the
# closed loop (loop.cpp: path → design → fit → optimum → verification) with its resumable run store.
add_library(terra_calibrate STATIC design.cpp surface.cpp optimize.cpp runs.cpp store.cpp loop.cpp report.cpp loop_report.cpp)
add_library(terra::calibrate ALIAS terra_calibrate)
set_target_properties(terra_calibrate PROPERTIES EXPORT_NAME calibrate POSITION_INDEPENDENT_CODE ON)
# Public headers: include/terra/calibrate/. src/common: header-only helpers shared inside the project
# (common/json.hpp, common/hash.hpp), used by the .cpp files only.
target_include_directories(terra_calibrate PRIVATE ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)  # the loop's worker threads
target_link_libraries(terra_calibrate PUBLIC terra_model Eigen3::Eigen Threads::Threads PRIVATE terra_runtime GSL::gsl fmt::fmt nlohmann_json::nlohmann_json $<BUILD_INTERFACE:terra_warnings>)

# terra::calibrate_repose: the DEM repose test as the loop's response (repose.cpp), with the DEM.
if(TARGET terra_dem)
  add_library(terra_calibrate_repose STATIC repose.cpp)
  add_library(terra::calibrate_repose ALIAS terra_calibrate_repose)
  set_target_properties(terra_calibrate_repose PROPERTIES EXPORT_NAME calibrate_repose POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(terra_calibrate_repose PUBLIC terra_calibrate terra_dem PRIVATE fmt::fmt $<BUILD_INTERFACE:terra_warnings>)
endif()
