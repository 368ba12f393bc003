# One replanning attempt of the box_pose loop (published on ~replan_status).
Header header          # stamp: the instant the start state was taken (= the new trajectory's t = 0)
time box_stamp         # header.stamp of the box_pose this attempt answered
uint32 plan_id         # the plan id a published trajectory carries (0 when nothing was published)
string status          # PlanStatus name (ok, no_candidate, ...), invalid_request, invalid_query, or
                       # committed (the commit time was reached: no more replans of this throw)
string reason
bool published         # a new ~trajectory and ~release were published
float64 latency_ms     # box_pose receipt to publication (planning + conversion)
float64 plan_ms        # the planner's own time (ThrowPlan timing total; NaN-free, 0 if none)
float64 elapsed        # s into the previous trajectory at which the start state was sampled
