// The stepper of a continuation run (internal to continuation/): one branch traced step by
// step, tangent predictor, pseudo-arclength corrector and step control, the branch's ends, the
// events of each step (test_functions.hpp) and the mesh adaptation (docs/theory.md sections 6-7).
#pragma once

#include "continuation/continuation.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace swimcont::detail {

void set_stop(Branch& branch, StopReason reason, std::string message);
// A branch that has ended, whatever the reason: its last point labelled "end" (unless it is a
// labelled point already), and the callback told once.
void finish_branch(Branch& branch, int& next_label, const StepCallback& callback);

// Where a branch starts: an orbit at the start parameter (corrected first), or a branch point
// with the tangent to leave it along (tangent set: no correction there, no detection on the
// first step, whose size is first_step).
struct BranchStart {
  const Eigen::VectorXd& u;
  double lambda = 0.0;
  const Eigen::VectorXd* tangent = nullptr;
  double first_step = 0.0;  // 0: settings.ds
};

// The order in which the events located on one step are stored (and labelled): by their
// arclength from the step's start; events that coincide to 1e-9 of it (two tests with the same
// zero, as the extrema of d and of V_bar = d / T at a fixed period, located apart only by
// rounding) in the order of their tests, so that rounding does not decide their labels.
std::vector<size_t> storage_order(const std::vector<double>& arclength);

// Traces one branch on the corrector's current system into `branch` (its points, special points
// labelled from next_label, stop reason); an error ends the branch with StopReason::error.
void trace_branch(ContinuationRun::Impl& impl, const ContinuationSettings& settings, Branch& branch,
                  const BranchStart& start, int& next_label, const StepCallback& callback);

}  // namespace swimcont::detail
