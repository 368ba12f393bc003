# bench_fcl links the FCL checker library directly, its reference fcl_check::v1
# (tests/reference/fcl_v1) and the plan bench's targets (core/apps/experiments); the random
# trajectories come from the trajectory/jerk_limited plugin through the registry, and --planned
# runs the config's planner (every plugin panda_ball.yaml loads).
target_link_libraries(${BENCH_TARGET} PRIVATE throwkit_fcl throwkit_reference_fcl_v1 throwkit_experiments)
foreach(t throwkit_trajectory_jerk_limited throwkit_feasibility_fcl throwkit_feasibility_hedgehog
          throwkit_flight_gravity throwkit_effector_finger)
  if(TARGET ${t})
    add_dependencies(${BENCH_TARGET} ${t})
  endif()
endforeach()
