# The every-sample verifier: torque and Cartesian tool speed evaluated at every sample (dense grid
# plus segment boundaries) with no bounds or shortcuts; the earliest violation. The shipped
# verifier (core/src/verifier.cpp) must report the same.
add_library(throwkit_reference_verifier STATIC verify_every_sample.cpp)
target_include_directories(throwkit_reference_verifier PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(throwkit_reference_verifier PUBLIC throwkit_core)
target_compile_options(throwkit_reference_verifier PRIVATE ${THROWKIT_WARNINGS})
