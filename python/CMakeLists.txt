# Python bindings (issue 16): the package throwkit (python/throwkit/__init__.py and the compiled
# extension _throwkit) built into <build>/python/throwkit, so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import throwkit"
# works. Built for Debian's /usr/bin/python3 unless THROWKIT_PYTHON_EXECUTABLE names another
# interpreter (a pyenv python3 earlier on PATH is not picked up by accident).
set(THROWKIT_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the bindings are built for")
set(Python3_EXECUTABLE ${THROWKIT_PYTHON_EXECUTABLE})
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "throwkit Python bindings: skipped (no Python 3 development files for ${THROWKIT_PYTHON_EXECUTABLE}; "
                 "scripts/install-deps.sh installs python3-dev)")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "throwkit Python bindings: skipped (pybind11 not found; scripts/install-deps.sh installs pybind11-dev)")
  return()
endif()
message(STATUS "throwkit Python bindings: for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

set(THROWKIT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(GLOB THROWKIT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(throwkit_python MODULE ${THROWKIT_PYTHON_SOURCES})
target_link_libraries(throwkit_python PRIVATE throwkit_core throwkit::experiments)
target_compile_options(throwkit_python PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_python PROPERTIES
  OUTPUT_NAME _throwkit
  LIBRARY_OUTPUT_DIRECTORY ${THROWKIT_PYTHON_DIR}/throwkit
  # installed into <prefix>/lib/python3/dist-packages/throwkit: libthrowkit is in <prefix>/<libdir>
  INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
# The plugins are found relative to libthrowkit; the module needs them built to be useful.
get_property(THROWKIT_PY_PLUGINS GLOBAL PROPERTY THROWKIT_PLUGIN_TARGETS)
if(THROWKIT_PY_PLUGINS)
  add_dependencies(throwkit_python ${THROWKIT_PY_PLUGINS})
endif()

file(GLOB THROWKIT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/throwkit/*.py)
foreach(f ${THROWKIT_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${THROWKIT_PYTHON_DIR}/throwkit/${name} COPYONLY)
endforeach()

# Debian's interpreter reads <prefix>/lib/python3/dist-packages.
set(THROWKIT_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the throwkit Python package is installed (relative to the prefix)")
install(TARGETS throwkit_python LIBRARY DESTINATION ${THROWKIT_PYTHON_INSTALL_DIR}/throwkit)
install(FILES ${THROWKIT_PYTHON_FILES} DESTINATION ${THROWKIT_PYTHON_INSTALL_DIR}/throwkit)

# pytest (Debian's python3-pytest) on python/tests, against the build tree's package and CLI.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE THROWKIT_PYTEST_MISSING
                OUTPUT_QUIET ERROR_QUIET)
if(THROWKIT_PYTEST_MISSING)
  message(STATUS "throwkit Python tests: not added (${Python3_EXECUTABLE} lacks pytest or numpy; "
                 "scripts/install-deps.sh installs python3-pytest python3-numpy)")
  return()
endif()
set(THROWKIT_PY_TEST_ENV
  "PYTHONPATH=${THROWKIT_PYTHON_DIR}"
  "THROWKIT_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache"
  "THROWKIT_CLI=$<TARGET_FILE:throwkit>"
  "THROWKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "THROWKIT_BUILD_DIR=${CMAKE_BINARY_DIR}"
  "THROWKIT_CMAKE=${CMAKE_COMMAND}"
  "MPLBACKEND=Agg")
add_test(NAME python_bindings
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_bindings PROPERTIES TIMEOUT 600 ENVIRONMENT "${THROWKIT_PY_TEST_ENV}")
