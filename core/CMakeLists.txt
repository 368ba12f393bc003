# throwkit::core — the library every plugin and the CLI link against.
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
# Folders the registry searches by default (THROWKIT_PLUGIN_PATH comes first).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_paths.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/throwkit/build_paths.hpp @ONLY)
install(TARGETS throwkit_core EXPORT throwkitTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/throwkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The pick-and-throw sequence (OMPL + the FCL checker of plugins/feasibility_fcl): own static library.
add_subdirectory(sequence)

# The command-line program.
file(GLOB THROWKIT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(throwkit ${THROWKIT_CLI_SOURCES})
target_compile_options(throwkit PRIVATE ${THROWKIT_WARNINGS})
target_link_libraries(throwkit PRIVATE throwkit_core throwkit_sequence CLI11::CLI11 Threads::Threads)
target_include_directories(throwkit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_target_properties(throwkit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS throwkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
