# Bindings: the C API (terra_c, bindings/c/terra.h) and the Python module (pybind11).

# --- C API ----------------------------------------------------------------------------------------
if(TERRA_BUILD_C)
# The soname carries the header's TERRA_API_VERSION (libterra_c.so.3), which counts the changes of its
# structs and signatures; the file is libterra_c.so.API.MINOR.PATCH.
file(STRINGS c/terra.h api_line REGEX "^#define TERRA_API_VERSION [0-9]+")
string(REGEX REPLACE "^#define TERRA_API_VERSION ([0-9]+).*" "\\1" TERRA_API_VERSION "${api_line}")
add_library(terra_c SHARED c/terra_c.cpp)
add_library(terra::c ALIAS terra_c)
set_target_properties(terra_c PROPERTIES EXPORT_NAME c VERSION ${TERRA_API_VERSION}.${PROJECT_VERSION_MINOR}.${PROJECT_VERSION_PATCH}
                                         SOVERSION ${TERRA_API_VERSION}
                                         C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
target_include_directories(terra_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/c>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(terra_c PRIVATE terra_model terra_io terra_dynamics $<BUILD_INTERFACE:terra_warnings>)
target_compile_definitions(terra_c PRIVATE TERRA_VERSION="${PROJECT_VERSION}")
target_link_options(terra_c PRIVATE -Wl,--exclude-libs,ALL)  # export the C API only, not the static libs inside
install(FILES c/terra.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS terra_c EXPORT terraTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

if(TERRA_BUILD_TESTS)
  enable_language(C)
  find_package(Threads REQUIRED)
  add_executable(test_terra_c c/tests/test_terra_c.c)
  set_target_properties(test_terra_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(test_terra_c PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(test_terra_c PRIVATE terra_c Threads::Threads m)
  add_test(NAME "c api: test_terra_c" COMMAND test_terra_c ${PROJECT_SOURCE_DIR}/models)
  add_executable(test_no_alloc c/tests/test_no_alloc.cpp)
  target_link_libraries(test_no_alloc PRIVATE terra_c terra_model terra_warnings)
  add_test(NAME "c api: no allocation per solve" COMMAND test_no_alloc ${PROJECT_SOURCE_DIR}/models)
  set_tests_properties("c api: no allocation per solve" PROPERTIES PASS_REGULAR_EXPRESSION "PASS")
endif()
endif()

# --- Python ---------------------------------------------------------------------------------------
# Built for Debian's interpreter (/usr/bin/python3 by default: the python3 first on PATH may be
# another one, without Debian's numpy, pytest and matplotlib). Override with -DTERRA_PYTHON=...
if(TERRA_BUILD_PYTHON)
  if(NOT DEFINED TERRA_PYTHON)
    if(EXISTS /usr/bin/python3)
      set(TERRA_PYTHON /usr/bin/python3)
    else()
      find_program(TERRA_PYTHON python3 REQUIRED)
    endif()
  endif()
  set(Python_EXECUTABLE ${TERRA_PYTHON} CACHE FILEPATH "Python for the terra module" FORCE)
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  # The package terra: build/python/terra/{__init__.py,_terra*.so} (PYTHONPATH=build/python), the
  # extension terra._terra re-exported by bindings/python/terra/__init__.py.
  pybind11_add_module(terra_python NO_EXTRAS python/terra_python.cpp)
  target_include_directories(terra_python PRIVATE ${PROJECT_SOURCE_DIR}/src)  # common/toml.hpp
  set_target_properties(terra_python PROPERTIES OUTPUT_NAME _terra LIBRARY_OUTPUT_DIRECTORY
                                                ${PROJECT_BINARY_DIR}/python/terra)
  configure_file(python/terra/__init__.py ${PROJECT_BINARY_DIR}/python/terra/__init__.py COPYONLY)
  file(GLOB _terra_stale_module ${PROJECT_BINARY_DIR}/python/terra.*.so)  # the module before it was a package
  if(_terra_stale_module)
    file(REMOVE ${_terra_stale_module})
  endif()
  target_link_libraries(terra_python PRIVATE terra_model terra_autodiff terra_io terra_diagnose terra_runtime terra_bevameter
                                           terra_dynamics terra_vehicle fmt::fmt
                                           terra_warnings)
  target_compile_definitions(terra_python PRIVATE TERRA_VERSION="${PROJECT_VERSION}"
                                                  TERRA_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  # Installed as the package terra with its own copy of the model files (terra/models: what
  # Model.default() and terra.models_dir use there), in the install component `python` (the
  # wheel of bindings/python/build_backend installs that component alone). The default is where
  # Debian's python3 looks under the prefix /usr (the .deb, CPACK_PACKAGING_INSTALL_PREFIX).
  set(TERRA_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
      "Where the Python package terra is installed, relative to the install prefix")
  install(TARGETS terra_python LIBRARY DESTINATION ${TERRA_PYTHON_INSTALL_DIR}/terra COMPONENT python)
  install(FILES python/terra/__init__.py DESTINATION ${TERRA_PYTHON_INSTALL_DIR}/terra COMPONENT python)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${TERRA_PYTHON_INSTALL_DIR}/terra/models COMPONENT python
          FILES_MATCHING PATTERN "*.toml" PATTERN "*.md")
  # the .deb's (top-level CMakeLists.txt, CPack): the extension loads in this Python minor version only
  math(EXPR _terra_python_next "${Python_VERSION_MINOR} + 1")
  set(TERRA_DEB_PYTHON_DEPENDS "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${_terra_python_next}), python3-numpy"
      PARENT_SCOPE)
  if(TERRA_BUILD_TESTS AND TARGET terra_cli)
    add_test(NAME "python: pytest" COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                           ${CMAKE_CURRENT_SOURCE_DIR}/python/tests)
    set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
    if(TERRA_SANITIZE)
      # the interpreter is not instrumented: the sanitizer runtime must be loaded first, and
      # CPython's own allocations at exit are not ours to report
      # (libstdc++ too: the interpreter does not link it, and ASan's __cxa_throw interceptor needs it)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_lib
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE stdcxx_lib
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND python_env "LD_PRELOAD=${asan_lib}:${stdcxx_lib}" "ASAN_OPTIONS=detect_leaks=0")
    endif()
    set_tests_properties("python: pytest" PROPERTIES ENVIRONMENT "${python_env};TERRA_CLI=$<TARGET_FILE:terra_cli>")
    add_test(NAME "python: example" COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/examples/slip_sweep.py
                                            ${CMAKE_CURRENT_BINARY_DIR}/example_sweep.png)
    set_tests_properties("python: example" PROPERTIES ENVIRONMENT "${python_env}")
  endif()
endif()

# --- FMU ------------------------------------------------------------------------------------------
if(TERRA_BUILD_FMU)
  add_subdirectory(fmu)
endif()
