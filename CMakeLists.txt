cmake_minimum_required(VERSION 3.25)
project(throwkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(THROWKIT_BUILD_TESTS "Build the tests" ON)
option(THROWKIT_BUILD_BENCH "Build the benchmarks" ON)
option(THROWKIT_WITH_MUJOCO "Build the MuJoCo simulator plugin and MuJoCo-based tests" ON)

include(GNUInstallDirs)
# Installed programs and plugins find libthrowkit next to them, wherever the prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..")
set(THROWKIT_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/throwkit/plugins")
set(THROWKIT_PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/plugins_out")
set(THROWKIT_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/throwkit")

set(THROWKIT_WARNINGS -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(ignition-plugin1 REQUIRED COMPONENTS loader register)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(fcl REQUIRED)
find_package(NLopt REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ThrowkitPlugin)

# The layers, each on the ones before it: the core library, the plugins (and the small
# libraries some of them export), the applications (experiments, the pick-and-throw sequence),
# the command-line program.
add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(core/apps)
add_subdirectory(core/cli)

# Reference implementations the tests and benchmarks check the shipped ones against (never
# linked into a shipped library or program).
if(THROWKIT_BUILD_TESTS OR THROWKIT_BUILD_BENCH)
  add_subdirectory(tests/reference)
endif()
if(THROWKIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(THROWKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- installable package: find_package(throwkit) for out-of-tree plugins ----
include(CMakePackageConfigHelpers)
install(EXPORT throwkitTargets NAMESPACE throwkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/throwkit)
configure_package_config_file(cmake/throwkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/throwkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/throwkit
  PATH_VARS THROWKIT_PLUGIN_INSTALL_DIR THROWKIT_DATA_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/throwkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
# The build-tree package, for the ROS package (scripts/build.sh: -Dthrowkit_DIR=<build>/throwkit-build).
export(EXPORT throwkitTargets NAMESPACE throwkit:: FILE ${CMAKE_BINARY_DIR}/throwkit-build/throwkitTargets.cmake)
configure_file(ros/cmake/throwkitBuildConfig.cmake.in ${CMAKE_BINARY_DIR}/throwkit-build/throwkitConfig.cmake @ONLY)
configure_file(${CMAKE_CURRENT_BINARY_DIR}/throwkitConfigVersion.cmake
  ${CMAKE_BINARY_DIR}/throwkit-build/throwkitConfigVersion.cmake COPYONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/throwkitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/throwkitConfigVersion.cmake
              cmake/ThrowkitPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/throwkit)
# The data the shipped configs reference (paths relative to each config: ../robots, ../objects,
# ../tools, ../data); libthrowkit finds this folder relative to itself (install_paths.hpp).
install(DIRECTORY robots objects configs tools data DESTINATION ${THROWKIT_DATA_INSTALL_DIR})
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ---- Debian package: `cpack -G DEB` in the build folder, or scripts/build-deb.sh ----
# Runtime dependencies are computed by dpkg-shlibdeps from the shipped binaries; what a plugin
# author needs to build against the exported CMake package (the -dev packages its
# find_dependency calls need, a compiler and CMake) is Recommended, so a user who only runs
# `throwkit` does not pull in a toolchain (docs/install.md).
set(CPACK_PACKAGE_NAME throwkit)
set(CPACK_PACKAGE_VENDOR "throwkit")
set(CPACK_PACKAGE_CONTACT "throwkit maintainers <throwkit@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Plans verified robot throws into a box (library, plugins, CLI)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
  ${CMAKE_BINARY_DIR}/core ${CMAKE_BINARY_DIR}/core/apps/experiments ${CMAKE_BINARY_DIR}/core/apps/sequence)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "cmake (>= 3.25), g++, libeigen3-dev, libyaml-cpp-dev, liburdfdom-dev, libignition-plugin-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)  # fast; the package test builds it
include(CPack)
# Python bindings (python/CMakeLists.txt; skipped with a message when pybind11 is missing).
option(THROWKIT_BUILD_PYTHON "Build the throwkit Python module (pybind11) into <build>/python" ON)
if(THROWKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/Sanitizers.cmake)
