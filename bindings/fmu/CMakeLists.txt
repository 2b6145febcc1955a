# The wheel FMU (FMI 2.0 Co-Simulation and Model Exchange): terra_wheel.fmu in the build directory,
# made by the target terra_fmu (part of ALL). Its parts: the binary (binaries/linux64/terra_wheel.so,
# only the fmi2 functions exported), modelDescription.xml written by terra_fmu_describe from the same
# variable table, the bundled models (resources/models) and documentation/README.md. Zipped with
# CMake's own `tar --format=zip`.

# The default model (terra solve's: dry sand, 205/55 R16 slick, the seed paper's contact rule) is
# compiled in, and the GUID names this version and this variable table.
set(fmu_default_files ${PROJECT_SOURCE_DIR}/models/soils/dry_sand.toml ${PROJECT_SOURCE_DIR}/models/wheels/205_55_R16_slick.toml
                      ${PROJECT_SOURCE_DIR}/models/contact/seed_paper.toml)
set(TERRA_FMU_DEFAULT_MODEL "")
foreach(f IN LISTS fmu_default_files)
  file(READ ${f} text)
  string(APPEND TERRA_FMU_DEFAULT_MODEL "${text}\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${fmu_default_files} ${CMAKE_CURRENT_SOURCE_DIR}/wheel_fmu.cpp)
file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/wheel_fmu.cpp table_hash)
string(SHA256 model_hash "${TERRA_FMU_DEFAULT_MODEL}")
string(UUID fmu_uuid NAMESPACE 6ba7b811-9dad-11d1-80b4-00c04fd430c8 NAME "terra_wheel ${PROJECT_VERSION} ${table_hash} ${model_hash}"
       TYPE SHA1)
set(TERRA_FMU_GUID "{${fmu_uuid}}")
configure_file(terra_fmu_defaults.h.in ${CMAKE_CURRENT_BINARY_DIR}/terra_fmu_defaults.h @ONLY)

# The variables and the solve, shared by the binary and the description writer.
add_library(terra_fmu_core OBJECT wheel_fmu.cpp)
set_target_properties(terra_fmu_core PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                                VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(terra_fmu_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(terra_fmu_core PUBLIC terra_model terra_io PRIVATE terra_warnings)

add_library(terra_wheel_fmu MODULE fmi2_wheel.cpp)
set_target_properties(terra_wheel_fmu PROPERTIES OUTPUT_NAME terra_wheel PREFIX "" SUFFIX ".so" CXX_VISIBILITY_PRESET hidden
                                                 VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(terra_wheel_fmu PRIVATE terra_fmu_core terra_warnings)
target_link_options(terra_wheel_fmu PRIVATE -Wl,--exclude-libs,ALL -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
set_property(TARGET terra_wheel_fmu APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

add_executable(terra_fmu_describe describe.cpp)
target_link_libraries(terra_fmu_describe PRIVATE terra_fmu_core fmt::fmt terra_warnings)
target_compile_definitions(terra_fmu_describe PRIVATE TERRA_VERSION="${PROJECT_VERSION}")

set(fmu_stage ${CMAKE_CURRENT_BINARY_DIR}/terra_wheel)
set(TERRA_FMU_FILE ${PROJECT_BINARY_DIR}/terra_wheel.fmu CACHE INTERNAL "the wheel FMU")
add_custom_command(
  OUTPUT ${TERRA_FMU_FILE}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${fmu_stage}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fmu_stage}/binaries/linux64 ${fmu_stage}/documentation ${fmu_stage}/resources
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:terra_wheel_fmu> ${fmu_stage}/binaries/linux64/terra_wheel.so
  COMMAND terra_fmu_describe ${fmu_stage}/modelDescription.xml
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/models ${fmu_stage}/resources/models
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/README.md ${fmu_stage}/documentation/README.md
  COMMAND ${CMAKE_COMMAND} -E rm -f ${TERRA_FMU_FILE}
  COMMAND ${CMAKE_COMMAND} -E chdir ${fmu_stage} ${CMAKE_COMMAND} -E tar cf ${TERRA_FMU_FILE} --format=zip
          modelDescription.xml binaries resources documentation
  DEPENDS terra_wheel_fmu terra_fmu_describe ${CMAKE_CURRENT_SOURCE_DIR}/README.md
  COMMENT "Writing terra_wheel.fmu"
  VERBATIM)
add_custom_target(terra_fmu ALL DEPENDS ${TERRA_FMU_FILE})
install(FILES ${TERRA_FMU_FILE} DESTINATION ${CMAKE_INSTALL_DATADIR}/terra)

if(TERRA_BUILD_TESTS)
  enable_language(C)
  find_package(LibXml2 REQUIRED)  # the master's check of modelDescription.xml (Debian libxml2-dev)
  add_executable(fmu_master tests/fmu_master.c)
  set_target_properties(fmu_master PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(fmu_master PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(fmu_master PRIVATE _XOPEN_SOURCE=700 TERRA_CMAKE="${CMAKE_COMMAND}")
  target_include_directories(fmu_master PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fmu_master PRIVATE LibXml2::LibXml2 ${CMAKE_DL_LIBS} m)
  add_dependencies(fmu_master terra_fmu)
  set(fmu_python ${TERRA_PYTHON})
  if(NOT fmu_python)
    find_program(fmu_python NAMES python3 REQUIRED)
  endif()
  if(TARGET terra_cli)
    add_test(NAME "fmu: wheel" COMMAND ${fmu_python} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_fmu.py
                                       $<TARGET_FILE:fmu_master> ${TERRA_FMU_FILE} $<TARGET_FILE:terra_cli>
                                       ${CMAKE_CURRENT_BINARY_DIR}/test_work)
  endif()
endif()
