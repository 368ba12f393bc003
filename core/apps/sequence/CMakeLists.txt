# throwkit_sequence: the pick-and-throw sequence (include/throwkit_apps/sequence.hpp) on the core
# library, OMPL and the FCL checker exported by plugins/feasibility_fcl (throwkit_fcl); OMPL and
# FCL headers stay in src/.
add_library(throwkit_sequence STATIC src/sequence.cpp)
target_include_directories(throwkit_sequence PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(throwkit_sequence PUBLIC throwkit_core PRIVATE throwkit_fcl throwkit_pneumatic ${OMPL_LIBRARIES})
target_include_directories(throwkit_sequence SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_options(throwkit_sequence PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_sequence PROPERTIES POSITION_INDEPENDENT_CODE ON)
