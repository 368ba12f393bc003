#pragma once
// Reference searches of the matcher (throwkit_hedgehog/matcher.hpp), for the tests and the bench
// that check the shipped match() against them:
//  - match_direct: the per-query form, no MatchTable: for every visited entry, forward
//    kinematics, the gripper rule, the Jacobian and the zonotope support at the joint-1-rotated
//    configuration. The same candidates as match() to rounding (the table turns stored data).
//  - match_table_order: every entry of the table looked up exactly, in table order, then closed
//    in margin order. The same candidates and reason as match(), bit for bit (match()'s fixed-base
//    best-first search must visit the same closes in the same order; its recount must tally the
//    same). Mobile base: match() itself (it is this search there).
// Both take the parameters and inputs of match() and are pure (thread-safe).
#include <string>

#include "throwkit_hedgehog/matcher.hpp"

namespace throwkit::hedgehog::reference {

ProposalResult match_direct(const Hedgehog& hh, const RobotModel& model, const FlightModel& flight,
                            const Brt* brt, const MatcherParams& mp, const ThrowQuery& query,
                            const std::string& source);

ProposalResult match_table_order(const Hedgehog& hh, const MatchTable& table, const RobotModel& model,
                                 const FlightModel& flight, const Brt* brt, const MatcherParams& mp,
                                 const ThrowQuery& query, const std::string& source);

}  // namespace throwkit::hedgehog::reference
