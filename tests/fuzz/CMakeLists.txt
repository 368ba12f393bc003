# The fuzz suite of issue 24 (docs/reliability.md, "Fuzz suite"): seeded-mutation targets for the readers
# (test_fuzz) and the server's request parser (fuzz_service.cpp). Label `fuzz`; CI runs each target
# for THROWKIT_FUZZ_SECONDS (default 3 s).
add_executable(test_fuzz test_fuzz.cpp fuzz_targets.cpp fuzz_driver.cpp fuzz_service.cpp test_fuzz_regressions.cpp)
target_link_libraries(test_fuzz PRIVATE throwkit_core throwkit_hedgehog GTest::gtest Threads::Threads)
target_compile_options(test_fuzz PRIVATE ${THROWKIT_WARNINGS})
target_compile_definitions(test_fuzz PRIVATE
  THROWKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  THROWKIT_BINARY_DIR="${CMAKE_BINARY_DIR}"
  THROWKIT_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
add_dependencies(test_fuzz ${THROWKIT_ALL_PLUGINS})
gtest_discover_tests(test_fuzz DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS fuzz TIMEOUT 600 ENVIRONMENT "THROWKIT_CACHE_DIR=${THROWKIT_TEST_CACHE}")
