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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# ---- library ---------------------------------------------------------------
file(GLOB SHANKCAL_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cc)
add_library(shankcal ${SHANKCAL_LIB_SOURCES})
add_library(shankcal::shankcal ALIAS shankcal)
target_include_directories(shankcal
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>
  PRIVATE
    ${PROJECT_SOURCE_DIR})  # problems/ is private to the library
target_link_libraries(shankcal
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(shankcal PRIVATE SHANKCAL_VERSION="${PROJECT_VERSION}")

function(shankcal_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  if(SHANKCAL_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()
shankcal_warnings(shankcal)

# ---- command-line tool -----------------------------------------------------
file(GLOB SHANKCAL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cc)
add_executable(shankcal_cli ${SHANKCAL_CLI_SOURCES})
set_target_properties(shankcal_cli PROPERTIES OUTPUT_NAME shankcal)
target_link_libraries(shankcal_cli PRIVATE shankcal CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(shankcal_cli PRIVATE SHANKCAL_VERSION="${PROJECT_VERSION}")
shankcal_warnings(shankcal_cli)

# ---- install / export ------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS shankcal EXPORT shankcalTargets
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
  add_subdirectory(tests)
endif()
if(SHANKCAL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
