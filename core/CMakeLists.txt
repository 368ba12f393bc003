# throwkit::core — the library every plugin and application links against. It includes no plugin
# header and links no plugin library: plugins/ builds on it, core/apps/ and core/cli/ on both.
file(GLOB THROWKIT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/planner/*.cpp)
add_library(throwkit_core SHARED ${THROWKIT_CORE_SOURCES})
add_library(throwkit::core ALIAS throwkit_core)
set_target_properties(throwkit_core PROPERTIES EXPORT_NAME core OUTPUT_NAME throwkit)
target_include_directories(throwkit_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(throwkit_core PRIVATE ${THROWKIT_WARNINGS})
target_link_libraries(throwkit_core
  PUBLIC Eigen3::Eigen yaml-cpp ignition-plugin1::register nlohmann_json::nlohmann_json
  PRIVATE urdfdom::urdfdom_model ignition-plugin1::loader Threads::Threads ${CMAKE_DL_LIBS})
# Where the library finds its plugins and data (install_paths.cpp): relative to itself once
# installed, the build tree's folders only when it is this build's own library. Two steps: the
# @VARIABLES@, then the generator expression naming the built library file.
file(RELATIVE_PATH THROWKIT_PLUGIN_DIR_FROM_LIBDIR /${CMAKE_INSTALL_LIBDIR} /${THROWKIT_PLUGIN_INSTALL_DIR})
file(RELATIVE_PATH THROWKIT_DATA_DIR_FROM_LIBDIR /${CMAKE_INSTALL_LIBDIR} /${THROWKIT_DATA_INSTALL_DIR})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_paths.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/build_paths.hpp.configured @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/throwkit/build_paths.hpp
  INPUT ${CMAKE_CURRENT_BINARY_DIR}/build_paths.hpp.configured)
install(TARGETS throwkit_core EXPORT throwkitTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/throwkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
