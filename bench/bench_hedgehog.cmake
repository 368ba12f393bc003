find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
target_include_directories(${BENCH_TARGET} PRIVATE ${GLPK_INCLUDE_DIR})
# the matcher's reference searches (tests/reference/matcher) and the plan bench's targets
target_link_libraries(${BENCH_TARGET} PRIVATE throwkit_hedgehog throwkit_reference_matcher throwkit_experiments
                                              ${GLPK_LIBRARY})
