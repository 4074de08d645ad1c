# Benchmarks (SHANKCAL_BUILD_BENCHMARKS=ON). See benchmarks/README.md.
#  - shankcal_micro_benchmarks: Google Benchmark (Debian's libbenchmark-dev) of the
#    parser, the STL, the grid sweep, one Ceres cost + Jacobian pass, one Ceres solve and
#    one Calibrate() on a simulated hour.
#  - shankcal_parse_only: reads one CSV and prints rows and MB/s, so that run_scaling.sh
#    measures the parse on the real files.
find_package(benchmark REQUIRED)

add_executable(shankcal_micro_benchmarks micro_benchmarks.cc)
target_link_libraries(shankcal_micro_benchmarks PRIVATE shankcal benchmark::benchmark Ceres::ceres)
target_include_directories(shankcal_micro_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/src)  # calibration/problems/
shankcal_warnings(shankcal_micro_benchmarks)

add_executable(shankcal_parse_only parse_only.cc)
target_link_libraries(shankcal_parse_only PRIVATE shankcal)
shankcal_warnings(shankcal_parse_only)

# The calibration on the shared NCSU recordings with an injected ramp, step and bias
# (README, "Results"): shankcal_realdata_injection ../shared/realdata
add_executable(shankcal_realdata_injection realdata_injection.cc)
target_link_libraries(shankcal_realdata_injection PRIVATE shankcal)
target_include_directories(shankcal_realdata_injection PRIVATE ${PROJECT_SOURCE_DIR}/src)  # testing/ncsu_labels.h
shankcal_warnings(shankcal_realdata_injection)
