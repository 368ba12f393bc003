# throwkit_sequence: the pick-and-throw sequence (throwkit/sequence.hpp). A separate static library
# because it needs OMPL and the FCL checker of plugins/feasibility_fcl (throwkit_fcl, which itself
# links throwkit_core); OMPL headers stay in sequence.cpp.
add_library(throwkit_sequence STATIC sequence.cpp)
target_link_libraries(throwkit_sequence PUBLIC throwkit_core PRIVATE throwkit_fcl throwkit_pneumatic ${OMPL_LIBRARIES})
target_include_directories(throwkit_sequence SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_options(throwkit_sequence PRIVATE ${THROWKIT_WARNINGS})
set_target_properties(throwkit_sequence PROPERTIES POSITION_INDEPENDENT_CODE ON)
