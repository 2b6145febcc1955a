cmake_minimum_required(VERSION 3.25)
project(terra VERSION 0.1.0 DESCRIPTION "Wheel–soil terramechanics: Bekker–Wong–Janosi model, CLI, DEM" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TERRA_BUILD_CLI "Build the terra command-line tool" ON)
option(TERRA_BUILD_TESTS "Build the tests" ON)
option(TERRA_BUILD_BENCH "Build the benchmark (Google Benchmark)" ON)
option(TERRA_BUILD_C "Build the C API (bindings/c)" ON)
option(TERRA_BUILD_PYTHON "Build the Python module (bindings/python, pybind11)" ON)
option(TERRA_BUILD_FMU "Build the wheel FMU, FMI 2.0 (bindings/fmu: terra_wheel.fmu, target terra_fmu)" ON)
option(TERRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TERRA_BUILD_DEM "Build the DEM kernel (src/dem) and terra dem" ON)
option(TERRA_FUZZ "Build the libFuzzer targets of the file readers (tests/fuzz; clang only)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings on, and clean, for everything terra compiles.
add_library(terra_warnings INTERFACE)
target_compile_options(terra_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                                -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference)
if(TERRA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer (tests/fuzz/run.sh): everything instrumented for coverage and built with ASan + UBSan;
# only the fuzz binaries link the fuzzer's main (tests/fuzz/CMakeLists.txt).
if(TERRA_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TERRA_FUZZ needs clang (libFuzzer): no fuzz targets with ${CMAKE_CXX_COMPILER_ID}; "
                  "configure with -DCMAKE_CXX_COMPILER=clang++-14")
  set(TERRA_FUZZ OFF)
endif()
if(TERRA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- terra::model: the header-only model -------------------------------------------------------
add_library(terra_model INTERFACE)
add_library(terra::model ALIAS terra_model)
set_target_properties(terra_model PROPERTIES EXPORT_NAME model)
target_include_directories(terra_model INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(terra_model INTERFACE cxx_std_20)
# The fast path's exp/log/sin/cos over four rim points come from glibc's libmvec (AVX2 variants,
# chosen at run time by include/terra/numerics/simd.hpp; part of libc6, nothing to install).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(terra_model INTERFACE mvec)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # JSON written (src/common/json.hpp) and read back (Debian nlohmann-json3-dev)
find_package(GSL REQUIRED)

# --- terra::autodiff: the model plus Eigen's AutoDiffScalar helpers (header-only) ----------------
add_library(terra_autodiff INTERFACE)
add_library(terra::autodiff ALIAS terra_autodiff)
set_target_properties(terra_autodiff PROPERTIES EXPORT_NAME autodiff)
target_link_libraries(terra_autodiff INTERFACE terra_model Eigen3::Eigen)

# --- terra::dynamics: the launch controller (terra/dynamics/launch.hpp; header-only) on Boost.Odeint -----
find_package(Boost 1.74 REQUIRED)  # Boost.Odeint is header-only (Debian libboost-dev)
add_library(terra_dynamics INTERFACE)
add_library(terra::dynamics ALIAS terra_dynamics)
set_target_properties(terra_dynamics PROPERTIES EXPORT_NAME dynamics)
target_link_libraries(terra_dynamics INTERFACE terra_model Boost::headers)

# --- terra::reference: the adaptive GSL path (QAGS + Brent) -------------------------------------
add_library(terra_reference src/reference/reference.cpp)
add_library(terra::reference ALIAS terra_reference)
set_target_properties(terra_reference PROPERTIES EXPORT_NAME reference POSITION_INDEPENDENT_CODE ON)
target_link_libraries(terra_reference PUBLIC terra_model PRIVATE GSL::gsl $<BUILD_INTERFACE:terra_warnings>)

# --- terra::io: model files (toml++), the DEM sweep CSV, the model at its points ----------------
add_library(terra_io src/io/model_file.cpp src/io/sweep_csv.cpp src/io/compare.cpp src/io/state_columns.cpp src/io/slip_sweep.cpp)
add_library(terra::io ALIAS terra_io)
set_target_properties(terra_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(terra_io PUBLIC terra_model PRIVATE fmt::fmt $<BUILD_INTERFACE:terra_warnings>)
# toml++ is header-only (Debian's libtomlplusplus-dev), used privately: nothing to export.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
target_include_directories(terra_io PRIVATE ${TOMLPP_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/src)  # src: common/toml.hpp

add_subdirectory(src/runtime)
add_subdirectory(src/bevameter)
add_subdirectory(src/dynamics)

set(TERRA_INSTALL_TARGETS terra_model terra_autodiff terra_dynamics terra_vehicle terra_reference terra_io terra_runtime terra_bevameter
                          terra_diagnose terra_calibrate)

add_subdirectory(src/diagnose)
set(TERRA_EXPORT_OPENMP OFF)
if(TERRA_BUILD_DEM)
  add_subdirectory(src/dem)
  list(APPEND TERRA_INSTALL_TARGETS terra_dem)
endif()
add_subdirectory(src/calibrate)  # after dem: terra::calibrate_repose is built with it
if(TARGET terra_calibrate_repose)
  list(APPEND TERRA_INSTALL_TARGETS terra_calibrate_repose)
endif()

if(TERRA_BUILD_CLI)
  add_subdirectory(src/plot)
  add_subdirectory(src/cli)
endif()

if(TERRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)  # with tests/fuzz (the regression drivers, and the fuzz targets with TERRA_FUZZ)
elseif(TERRA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TERRA_BUILD_C OR TERRA_BUILD_PYTHON OR TERRA_BUILD_FMU)
  add_subdirectory(bindings)
endif()

if(TERRA_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()

# --- install and package -------------------------------------------------------------------------
install(DIRECTORY include/terra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/terra/models FILES_MATCHING PATTERN "*.toml" PATTERN "*.md")
install(TARGETS ${TERRA_INSTALL_TARGETS} EXPORT terraTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT terraTargets NAMESPACE terra:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/terra)
configure_package_config_file(src/cmake/terraConfig.cmake.in ${PROJECT_BINARY_DIR}/terraConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/terra)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/terraConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/terraConfig.cmake ${PROJECT_BINARY_DIR}/terraConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/terra)

# --- the .deb: cpack -G DEB in a release build directory (tests/packaging/check.sh) ---------------
# Everything installed above, under /usr: the CLI, the libraries, headers and CMake package files,
# the model files (share/terra/models, where the CLI finds them beside bin/) and the Python package
# with its own models/ (TERRA_PYTHON_INSTALL_DIR, bindings/CMakeLists.txt). Depends: the shared
# libraries' packages (dpkg-shlibdeps), the -dev packages of terraConfig.cmake's find_dependency
# calls (Threads and OpenMP come with the compiler), the CLI's PLplot driver (loaded at run time,
# unseen by dpkg-shlibdeps) and the Python the extension was built for.
set(TERRA_PACKAGE_CONTACT "terra maintainers <terra@localhost>" CACHE STRING "The .deb's Maintainer field")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME terra)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${TERRA_PACKAGE_CONTACT}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # terra_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(_terra_deb_depends "libeigen3-dev (>= 3.3)" "libboost-dev (>= 1.74)" libgsl-dev libfmt-dev "nlohmann-json3-dev (>= 3)")
if(TERRA_BUILD_CLI)
  list(APPEND _terra_deb_depends plplot-driver-cairo fonts-dejavu-core)
endif()
if(TERRA_DEB_PYTHON_DEPENDS)
  list(APPEND _terra_deb_depends "${TERRA_DEB_PYTHON_DEPENDS}")
  if(IS_ABSOLUTE "${TERRA_PYTHON_INSTALL_DIR}")
    set(TERRA_DEB_PYTHON_PACKAGE ${TERRA_PYTHON_INSTALL_DIR}/terra)
  else()
    set(TERRA_DEB_PYTHON_PACKAGE ${CPACK_PACKAGING_INSTALL_PREFIX}/${TERRA_PYTHON_INSTALL_DIR}/terra)
  endif()
  configure_file(src/cmake/deb-prerm.in ${PROJECT_BINARY_DIR}/deb/prerm @ONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/deb/prerm)
endif()
list(JOIN _terra_deb_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
if(TERRA_BUILD_DEM)
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "liggghts, openmpi-bin")  # runs the decks terra dem export writes
endif()
include(CPack)
