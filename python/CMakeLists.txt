# The shankcal Python package (README, "Python"): the pybind11 extension _shankcal over the
# library, and python/shankcal/*.py beside it in ${CMAKE_BINARY_DIR}/python/shankcal, so
# that PYTHONPATH=build/python imports the freshly built package (the tests do).
# `cmake --install build --component python` puts it into SHANKCAL_PYTHON_INSTALL_DIR.
set(package_dir ${CMAKE_BINARY_DIR}/python/shankcal)

# NO_EXTRAS: no link-time optimisation, which only lengthens the build of one file.
pybind11_add_module(shankcal_python MODULE NO_EXTRAS _shankcal.cc)
set_target_properties(shankcal_python PROPERTIES
  OUTPUT_NAME _shankcal
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_include_directories(shankcal_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shankcal_python PRIVATE shankcal nlohmann_json::nlohmann_json)
shankcal_warnings(shankcal_python)

file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shankcal/*.py)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${package_dir}/${name} COPYONLY)
endforeach()

install(TARGETS shankcal_python LIBRARY DESTINATION ${SHANKCAL_PYTHON_INSTALL_DIR}/shankcal
  COMPONENT python)
install(FILES ${package_sources} DESTINATION ${SHANKCAL_PYTHON_INSTALL_DIR}/shankcal
  COMPONENT python)
