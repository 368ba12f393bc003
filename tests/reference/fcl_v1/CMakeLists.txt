# throwkit_reference_fcl_v1: the reference FCL checker fcl_check::v1 (collision_checker_v1.hpp).
add_library(throwkit_reference_fcl_v1 STATIC collision_checker_v1.cpp)
target_include_directories(throwkit_reference_fcl_v1 PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(throwkit_reference_fcl_v1 PUBLIC throwkit_fcl PRIVATE fcl)
target_compile_options(throwkit_reference_fcl_v1 PRIVATE ${THROWKIT_WARNINGS})
