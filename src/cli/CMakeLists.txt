find_package(CLI11 REQUIRED)
add_executable(terra_cli main.cpp common.cpp solve.cpp sweep.cpp diagnose.cpp synth.cpp launch.cpp brake.cpp rsm.cpp calibrate.cpp
                         compare.cpp bevameter_fit.cpp)
set_target_properties(terra_cli PROPERTIES OUTPUT_NAME terra RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(terra_cli PRIVATE terra_model terra_io terra_diagnose terra_calibrate terra_reference terra_plot terra_runtime terra_bevameter terra_dynamics terra_vehicle fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11 terra_warnings)
target_include_directories(terra_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)  # common/json.hpp
target_compile_definitions(terra_cli PRIVATE TERRA_VERSION="${PROJECT_VERSION}"
  TERRA_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  TERRA_INSTALL_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/terra/models")
if(TARGET terra_dem)  # terra dem (TERRA_BUILD_DEM)
  target_sources(terra_cli PRIVATE dem.cpp bin.cpp bin_options.cpp dem_tire.cpp dem_exchange.cpp bevameter.cpp)
  target_link_libraries(terra_cli PRIVATE terra_dem)
  target_compile_definitions(terra_cli PRIVATE TERRA_HAVE_DEM)
  # terra calibrate repose --response dem: the DEM repose test (src/dem/repose.cpp, terra::dem::run_repose).
  get_target_property(_terra_dem_sources terra_dem SOURCES)
  list(FILTER _terra_dem_sources INCLUDE REGEX "(^|/)repose\\.cpp$")
  if(_terra_dem_sources AND TARGET terra_calibrate_repose)
    target_link_libraries(terra_cli PRIVATE terra_calibrate_repose)
    target_compile_definitions(terra_cli PRIVATE TERRA_HAVE_REPOSE)
  endif()
endif()
install(TARGETS terra_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
