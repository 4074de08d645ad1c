# One GoogleTest program per layer, built from the *_test.cc files beside that layer's
# code (src/<layer>/), plus the layer check. Test helpers live in src/testing/.
find_package(GTest REQUIRED)
include(GoogleTest)

# Real recordings live beside the repository, not in it; tests that need them skip
# cleanly when the folder is absent (a user's clone does not have it).
get_filename_component(SHANKCAL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# The test programs' own code is compiled at -O1, whatever the build type: what they
# test is the library, built with the build type's flags; the tests' code only drives it,
# and at -O3 it took 1.6x as long to compile as at -O1 (csv_reader_test.cc, 14.2 s ->
# 8.9 s of CPU). Not lower: inline functions the tests share with the library (Eigen's)
# may be linked from the tests' copies, and at -O0 the suite ran 3x slower.
set(SHANKCAL_TEST_OPTIMIZATION "-O1" CACHE STRING
  "Optimisation flag for the test programs' own code (the library keeps the build type's)")

# shankcal_layer_tests(LAYER LIBS <targets>): LIBS are what the tests use beyond the layer
# (a calibration test simulates its data, say).
function(shankcal_layer_tests layer)
  cmake_parse_arguments(TESTS "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*_test.cc)
  set(target shankcal_${layer}_tests)
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE ${SHANKCAL_TEST_OPTIMIZATION})
  target_link_libraries(${target} PRIVATE ${TESTS_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    SHANKCAL_SHARED_DIR="${SHANKCAL_SHARED_DIR}"
    SHANKCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHANKCAL_CLI_PATH="$<TARGET_FILE:shankcal_cli>")
  add_dependencies(${target} shankcal_cli)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endfunction()

shankcal_layer_tests(core LIBS shankcal_core)
shankcal_layer_tests(io LIBS shankcal_io shankcal_calibration shankcal_sim)
shankcal_layer_tests(estimators LIBS shankcal_estimators)
shankcal_layer_tests(calibration LIBS shankcal_calibration shankcal_io shankcal_sim
  Ceres::ceres)
shankcal_layer_tests(report LIBS shankcal_report shankcal_calibration shankcal_sim)
shankcal_layer_tests(sim LIBS shankcal_sim shankcal_estimators)
shankcal_layer_tests(cli LIBS shankcal_core nlohmann_json::nlohmann_json)

# The layers: includes and linked symbols point down the map only.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(layer_libraries)
foreach(layer core io estimators calibration report sim)
  list(APPEND layer_libraries "${layer}=$<TARGET_FILE:shankcal_${layer}>")
endforeach()
add_test(NAME Architecture.LayersPointDown
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
    --source ${PROJECT_SOURCE_DIR} --map "${SHANKCAL_LAYER_MAP}" ${layer_libraries})

# The cohort workflow (workflow/Snakefile) on five small recordings, through snakemake on
# this machine; skipped (exit 77) where snakemake is not installed.
add_test(NAME Workflow.Local
  COMMAND bash ${PROJECT_SOURCE_DIR}/workflow/tests/test_local.sh $<TARGET_FILE:shankcal_cli>)
set_tests_properties(Workflow.Local PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The real-data benchmarks (benchmarks/realdata_benchmark.py, realdata_false_steps.py) on a
# folder like a user's own: a simulated recording from a device with other axes, its
# mapping found by --axes auto; skipped (exit 77) without numpy.
add_test(NAME Benchmarks.RealDataOnAnotherDevice
  COMMAND bash ${PROJECT_SOURCE_DIR}/benchmarks/realdata_benchmark_test.sh $<TARGET_FILE:shankcal_cli>)
set_tests_properties(Benchmarks.RealDataOnAnotherDevice PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Python package (python/), through Debian's python3 and pytest, on the package just
# built (PYTHONPATH), against the CLI just built.
if(SHANKCAL_BUILD_PYTHON)
  add_test(NAME Python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SHANKCAL_CLI=$<TARGET_FILE:shankcal_cli>;SHANKCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endif()
