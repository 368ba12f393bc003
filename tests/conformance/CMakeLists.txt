# throwkit-conformance: one binary with an abstract TEST_P suite per plugin interface. ctest runs
# it once per spec in specs/*.yaml (in-tree plugins); plugin authors run it on their own library:
#   throwkit-conformance path/to/libmy_plugin.so [--config my.yaml]
file(GLOB THROWKIT_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(throwkit-conformance ${THROWKIT_CONFORMANCE_SOURCES})
target_link_libraries(throwkit-conformance PRIVATE throwkit_core GTest::gtest Threads::Threads)
target_compile_options(throwkit-conformance PRIVATE ${THROWKIT_WARNINGS})
target_include_directories(throwkit-conformance PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(throwkit-conformance PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS throwkit-conformance RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(THROWKIT_ALL_PLUGINS)
  add_dependencies(throwkit-conformance ${THROWKIT_ALL_PLUGINS})
endif()

file(GLOB THROWKIT_CONFORMANCE_SPECS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/specs/*.yaml)
foreach(spec ${THROWKIT_CONFORMANCE_SPECS})
  get_filename_component(name ${spec} NAME_WE)
  add_test(NAME conformance.${name} COMMAND throwkit-conformance --spec ${spec})
  set_tests_properties(conformance.${name} PROPERTIES TIMEOUT 900
    ENVIRONMENT "THROWKIT_CACHE_DIR=${THROWKIT_TEST_CACHE}")
endforeach()
# The registry's test plugin passes the interface-level checks too.
add_test(NAME conformance.test_vacuum_library
  COMMAND throwkit-conformance ${THROWKIT_TEST_PLUGIN_DIR}/libthrowkit_test_flight.so)
set_tests_properties(conformance.test_vacuum_library PROPERTIES
  ENVIRONMENT "THROWKIT_CACHE_DIR=${THROWKIT_TEST_CACHE}")
add_dependencies(throwkit-conformance throwkit_test_plugins)
