# feasibility/fcl: collision checks with FCL (find_package(fcl) in the top-level CMakeLists).
# The checker itself is a static library with a public include/ (throwkit_fcl/) that the plugin,
# the pick-and-throw sequence (core/apps/sequence), the tests and the bench link.
add_library(throwkit_fcl STATIC src/collision_checker.cpp)
target_include_directories(throwkit_fcl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(throwkit_fcl PUBLIC throwkit_core PRIVATE fcl)
target_compile_options(throwkit_fcl PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_fcl PROPERTIES POSITION_INDEPENDENT_CODE ON)

throwkit_add_plugin(throwkit_feasibility_fcl SOURCES src/feasibility_fcl.cpp LIBRARIES throwkit_fcl)
