cmake_minimum_required(VERSION 3.25)
project(shankcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHANKCAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHANKCAL_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" OFF)
option(SHANKCAL_NATIVE "Compile with -march=native (not portable)" OFF)
option(SHANKCAL_BUILD_PYTHON "Build the shankcal Python module (pybind11; README, \"Python\")"
  ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(SHANKCAL_BUILD_PYTHON)
  # Debian's python3, whose numpy, pandas and pytest come from apt: not whichever python3
  # is first on PATH (a pyenv one has neither, nor Debian's pybind11).
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SHANKCAL_PYTHON_INSTALL_DIR "${python_platlib}" CACHE PATH
    "Where 'cmake --install --component python' puts the shankcal package")
endif()

function(shankcal_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  if(SHANKCAL_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

# ---- layers ----------------------------------------------------------------
# Each folder under src/ is one layer and one static library, shankcal::<layer>, linked
# only to the layers below it (README, "Architecture"); scripts/check_layers.py, run as a
# test, checks that no file includes or calls a layer it is not linked to.
#   shankcal_layer(NAME DEPENDS <layers> [PRIVATE <targets>])
set(SHANKCAL_LAYER_MAP "" CACHE INTERNAL "layer:dependency,dependency;...")
function(shankcal_layer name)
  cmake_parse_arguments(LAYER "" "" "DEPENDS;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cc)
  list(FILTER sources EXCLUDE REGEX "_test\\.cc$")
  add_library(shankcal_${name} STATIC ${sources})
  add_library(shankcal::${name} ALIAS shankcal_${name})
  target_include_directories(shankcal_${name}
    PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:include>
    PRIVATE
      ${PROJECT_SOURCE_DIR}/src)  # internal headers: "core/median.h"
  set(targets)
  foreach(dependency ${LAYER_DEPENDS})
    list(APPEND targets shankcal_${dependency})
  endforeach()
  target_link_libraries(shankcal_${name} PUBLIC ${targets} Eigen3::Eigen PRIVATE ${LAYER_PRIVATE})
  target_compile_definitions(shankcal_${name} PRIVATE SHANKCAL_VERSION="${PROJECT_VERSION}")
  set_target_properties(shankcal_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  shankcal_warnings(shankcal_${name})
  string(REPLACE ";" "," deps "${LAYER_DEPENDS}")
  set(SHANKCAL_LAYER_MAP "${SHANKCAL_LAYER_MAP};${name}:${deps}" CACHE INTERNAL "")
endfunction()

set(SHANKCAL_LAYER_MAP "" CACHE INTERNAL "")
shankcal_layer(core PRIVATE Threads::Threads)
shankcal_layer(io DEPENDS core PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
shankcal_layer(estimators DEPENDS core PRIVATE Threads::Threads)
shankcal_layer(calibration DEPENDS core estimators PRIVATE Ceres::ceres Threads::Threads)
shankcal_layer(report DEPENDS core io estimators PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
shankcal_layer(sim DEPENDS core io PRIVATE nlohmann_json::nlohmann_json)

# The whole library, for users: find_package(shankcal) then shankcal::shankcal.
add_library(shankcal INTERFACE)
add_library(shankcal::shankcal ALIAS shankcal)
target_link_libraries(shankcal INTERFACE shankcal_core shankcal_io shankcal_estimators
  shankcal_calibration shankcal_report shankcal_sim)

# ---- command-line tool -----------------------------------------------------
file(GLOB SHANKCAL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cc)
list(FILTER SHANKCAL_CLI_SOURCES EXCLUDE REGEX "_test\\.cc$")
add_executable(shankcal_cli ${SHANKCAL_CLI_SOURCES})
set_target_properties(shankcal_cli PROPERTIES OUTPUT_NAME shankcal)
target_include_directories(shankcal_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shankcal_cli PRIVATE shankcal CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(shankcal_cli PRIVATE SHANKCAL_VERSION="${PROJECT_VERSION}")
shankcal_warnings(shankcal_cli)

# ---- Python module ---------------------------------------------------------
if(SHANKCAL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- install / export ------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS shankcal shankcal_core shankcal_io shankcal_estimators shankcal_calibration
  shankcal_report shankcal_sim EXPORT shankcalTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS shankcal_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/shankcal DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY datasets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shankcal/datasets)
install(EXPORT shankcalTargets NAMESPACE shankcal::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shankcal)
configure_package_config_file(cmake/shankcalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/shankcalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shankcal)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shankcalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shankcalConfig.cmake
  ${PROJECT_BINARY_DIR}/shankcalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shankcal)

# ---- tests -----------------------------------------------------------------
if(SHANKCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)  # one test program per layer, from the *_test.cc beside its code
endif()
if(SHANKCAL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
