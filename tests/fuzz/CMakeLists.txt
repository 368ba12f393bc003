# The fuzz suite of issue 24 (docs/reliability.md, "Fuzz suite"): seeded-mutation targets for the
# readers (test_fuzz: config, URDF, limits, object, cache files; and the regression tests of its
# findings) and for the server's request parser (test_fuzz_service). Label `fuzz`; CI runs each
# target for THROWKIT_FUZZ_SECONDS (default 3 s). test_fuzz needs no plugin (so a sanitizer build
# of it is the core library and the hedgehog library only); test_fuzz_service makes a Setup and
# so needs the plugins.
set(_tk_fuzz_defs
  THROWKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  THROWKIT_BINARY_DIR="${CMAKE_BINARY_DIR}"
  THROWKIT_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")

add_executable(test_fuzz test_fuzz.cpp fuzz_targets.cpp fuzz_driver.cpp test_fuzz_regressions.cpp)
target_link_libraries(test_fuzz PRIVATE throwkit_core throwkit_hedgehog GTest::gtest Threads::Threads)
target_compile_options(test_fuzz PRIVATE ${THROWKIT_WARNINGS})
target_compile_definitions(test_fuzz PRIVATE ${_tk_fuzz_defs})
gtest_discover_tests(test_fuzz DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS fuzz TIMEOUT 600 ENVIRONMENT "THROWKIT_CACHE_DIR=${THROWKIT_TEST_CACHE}")

add_executable(test_fuzz_service fuzz_service.cpp fuzz_driver.cpp)
target_link_libraries(test_fuzz_service PRIVATE throwkit_core GTest::gtest_main Threads::Threads)
target_compile_options(test_fuzz_service PRIVATE ${THROWKIT_WARNINGS})
target_compile_definitions(test_fuzz_service PRIVATE ${_tk_fuzz_defs})
add_dependencies(test_fuzz_service ${THROWKIT_ALL_PLUGINS})
gtest_discover_tests(test_fuzz_service DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS fuzz TIMEOUT 600 ENVIRONMENT "THROWKIT_CACHE_DIR=${THROWKIT_TEST_CACHE}")
