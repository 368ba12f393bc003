# throwkit_reference_matcher: the matcher's reference searches (matcher_reference.hpp), on the
# stages the shipped matcher exports (throwkit_hedgehog/match_stages.hpp).
add_library(throwkit_reference_matcher STATIC matcher_reference.cpp)
target_include_directories(throwkit_reference_matcher PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(throwkit_reference_matcher PUBLIC throwkit_hedgehog)
target_compile_options(throwkit_reference_matcher PRIVATE ${THROWKIT_WARNINGS})
