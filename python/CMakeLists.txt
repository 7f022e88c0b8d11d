# `import mvrp`: Python bindings, a thin pybind11 layer over the harness's library calls
# (python/mvrp_module.cc). Built with Debian's /usr/bin/python3 (the one with numpy and cv2).
if(NOT DEFINED PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the bindings are built for")
endif()
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE ${PYTHON_EXECUTABLE} CACHE FILEPATH "Python the bindings are built for")
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module mvrp is not built (apt-get install pybind11-dev)")
  return()
endif()

# The module is a shared object: the libraries it links are compiled position-independent.
set_target_properties(mvrp_util mvrp_estimator mvrp_vision mvrp_render mvrp_scene mvrp_pipeline
                      mvrp_report PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)
pybind11_add_module(mvrp_python mvrp_module.cc)
set_target_properties(mvrp_python PROPERTIES OUTPUT_NAME mvrp)
target_link_libraries(mvrp_python PRIVATE mvrp_report mvrp_warnings)
