# libFuzzer targets (README, "Bad input and faults"). A project of its own, built with
# Debian's clang by scripts/fuzz.sh into build-fuzz/; the library is recompiled here with
# the fuzzer's coverage instrumentation and AddressSanitizer + UBSan.
cmake_minimum_required(VERSION 3.25)
project(shankcal_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
# -O1: quick to build (CI builds this on every run), still fast to fuzz.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

get_filename_component(SHANKCAL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
# Eigen must allocate the way the uninstrumented Ceres does (scripts/sanitize.sh says why).
add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)

# What the fuzzers run, instrumented: the CSV reader (and the worker threads its chunks run
# on), the axis mapping, and the window, grid and calibration options' validation (the option fuzzer calls
# CalibrationOptions::Validate on every parsed command line).
set(CORE_SOURCES ${SHANKCAL_ROOT}/src/io/csv_reader.cc ${SHANKCAL_ROOT}/src/io/csv_file.cc
  ${SHANKCAL_ROOT}/src/io/csv_encoding.cc ${SHANKCAL_ROOT}/src/io/csv_columns.cc
  ${SHANKCAL_ROOT}/src/io/csv_rows.cc ${SHANKCAL_ROOT}/src/io/csv_chunks.cc
  ${SHANKCAL_ROOT}/src/io/csv_text.cc ${SHANKCAL_ROOT}/src/io/csv_time.cc
  ${SHANKCAL_ROOT}/src/io/axis_mapping.cc
  ${SHANKCAL_ROOT}/src/core/windows.cc ${SHANKCAL_ROOT}/src/core/calibration_options.cc
  ${SHANKCAL_ROOT}/src/core/worker_pool.cc ${SHANKCAL_ROOT}/src/estimators/grid_search.cc)
add_library(fuzz_core STATIC ${CORE_SOURCES})
target_include_directories(fuzz_core PUBLIC ${SHANKCAL_ROOT}/include ${SHANKCAL_ROOT}/src)
target_link_libraries(fuzz_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(fuzz_core PRIVATE ${SANITIZE} -fsanitize=fuzzer-no-link)

# The rest of the library (the solver, simulator, writers) is linked by the option-parser
# fuzzer but never run (nothing is run, only parsed and validated), so it is built
# plainly, which keeps this build short.
file(GLOB LIB_SOURCES CONFIGURE_DEPENDS ${SHANKCAL_ROOT}/src/core/*.cc
  ${SHANKCAL_ROOT}/src/io/*.cc ${SHANKCAL_ROOT}/src/estimators/*.cc
  ${SHANKCAL_ROOT}/src/calibration/*.cc ${SHANKCAL_ROOT}/src/report/*.cc
  ${SHANKCAL_ROOT}/src/sim/*.cc)
list(FILTER LIB_SOURCES EXCLUDE REGEX "_test\\.cc$")
list(REMOVE_ITEM LIB_SOURCES ${CORE_SOURCES})
add_library(fuzz_lib_plain STATIC ${LIB_SOURCES})
target_include_directories(fuzz_lib_plain PUBLIC ${SHANKCAL_ROOT}/include ${SHANKCAL_ROOT}/src)
target_link_libraries(fuzz_lib_plain PUBLIC fuzz_core nlohmann_json::nlohmann_json
  Ceres::ceres)
target_compile_options(fuzz_lib_plain PRIVATE -g0)
target_compile_definitions(fuzz_lib_plain PRIVATE SHANKCAL_VERSION="fuzz")

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${SHANKCAL_ROOT}/src/cli/*.cc)
list(FILTER CLI_SOURCES EXCLUDE REGEX "_test\\.cc$")
list(REMOVE_ITEM CLI_SOURCES ${SHANKCAL_ROOT}/src/cli/main.cc)
add_library(fuzz_cli STATIC ${CLI_SOURCES})
target_include_directories(fuzz_cli PUBLIC ${SHANKCAL_ROOT}/src/cli ${SHANKCAL_ROOT}/src)
target_link_libraries(fuzz_cli PUBLIC fuzz_lib_plain CLI11::CLI11)
target_compile_options(fuzz_cli PRIVATE ${SANITIZE} -fsanitize=fuzzer-no-link)
target_compile_definitions(fuzz_cli PRIVATE SHANKCAL_VERSION="fuzz")

# The plain library and the instrumented CLI as unity builds (batches of 8 files, one
# translation unit each), as scripts/sanitize.sh says why. Not fuzz_core: the CSV fuzzer
# links it alone, and a batch holding grid_search.cc beside the reader would then need the
# sweep that grid_search.cc calls, which only fuzz_lib_plain has.
set_target_properties(fuzz_lib_plain fuzz_cli PROPERTIES UNITY_BUILD ON)

foreach(target csv_reader_fuzzer cli_options_fuzzer)
  add_executable(${target} ${target}.cc)
  target_compile_options(${target} PRIVATE ${SANITIZE} -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE ${SANITIZE} -fsanitize=fuzzer)
endforeach()
target_link_libraries(csv_reader_fuzzer PRIVATE fuzz_core)
target_link_libraries(cli_options_fuzzer PRIVATE fuzz_cli)
