// Branch switching at a symmetry-breaking pitchfork and the end of an asymmetric branch on the
// symmetric one (internal to continuation/; docs/theory.md section 8). ContinuationRun::switch_at
// and add_known_pitchfork are defined with these (branch_switching.cpp).
#pragma once

#include "continuation/continuation.hpp"
#include "continuation/test_functions.hpp"

namespace swimcont::detail {

// An asymmetric branch whose step a -> b crosses the symmetric set next to a pitchfork already
// located on a symmetric branch (Impl::symmetric_pitchforks) ends on that pitchfork's orbit:
// true, with a moved onto the doubled mesh of its half period and `end` that orbit.
bool end_at_known_pitchfork(ContinuationRun::Impl& impl, PointState& a, const PointState& b, PointState& end);

// Orients the symmetry-breaking null vector x (node values and parameter, on `system`'s mesh) so
// that the first branch switched onto raises the mean of the first state whose mean x changes
// (by more than 1e-3 of the largest change): a deterministic branch order (docs/theory.md section 8).
void orient_symmetry_breaking(const CollocationSystem& system, Eigen::VectorXd& x);

}  // namespace swimcont::detail
