# terra::diagnose: measured data, bounded least squares, candidate effects, synthetic data.
add_library(terra_diagnose STATIC data.cpp fit.cpp diagnose.cpp synth.cpp report.cpp batch.cpp text.cpp)
set_target_properties(terra_diagnose PROPERTIES EXPORT_NAME diagnose POSITION_INDEPENDENT_CODE ON)
add_library(terra::diagnose ALIAS terra_diagnose)
# Public headers: include/terra/diagnose/. src/common: header-only helpers shared inside the project
# (common/json.hpp, common/batch_header.hpp, common/hash.hpp), used by the .cpp files only.
target_include_directories(terra_diagnose PRIVATE ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)  # a step's candidates on worker threads
target_link_libraries(terra_diagnose PUBLIC terra_model terra_autodiff terra_io Threads::Threads PRIVATE terra_runtime GSL::gsl fmt::fmt nlohmann_json::nlohmann_json $<BUILD_INTERFACE:terra_warnings>)
