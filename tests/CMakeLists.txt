find_package(GTest REQUIRED)
include(GoogleTest)

# Real recordings live beside the repository, not in it; tests that need them skip
# cleanly when the folder is absent (a user's clone does not have it).
get_filename_component(SHANKCAL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

file(GLOB SHANKCAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(shankcal_tests ${SHANKCAL_TEST_SOURCES})
target_include_directories(shankcal_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shankcal_tests PRIVATE shankcal Ceres::ceres nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
target_compile_definitions(shankcal_tests PRIVATE
  SHANKCAL_SHARED_DIR="${SHANKCAL_SHARED_DIR}"
  SHANKCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHANKCAL_CLI_PATH="$<TARGET_FILE:shankcal_cli>")
add_dependencies(shankcal_tests shankcal_cli)
gtest_discover_tests(shankcal_tests DISCOVERY_TIMEOUT 60)
