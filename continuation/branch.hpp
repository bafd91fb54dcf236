// What a continuation run produces: branches of periodic orbits, their points and the special
// points located on them (BifurcationKit's ContResult, AUTO-07p's b./s. files, as plain data).
#pragma once

#include "core/collocation.hpp"
#include "core/floquet.hpp"
#include "core/orbit_observables.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swimcont {

// One converged orbit on a branch.
struct BranchPoint {
  std::shared_ptr<const CollocationSystem> system;  // mesh and formulation of u
  Eigen::VectorXd u;        // collocation unknowns
  Eigen::VectorXd p;        // every parameter
  Eigen::VectorXd tangent;  // (du, d lambda), unit in the continuation norm; lambda = the free parameter
  FloquetMultipliers multipliers;   // full-period multipliers
  Eigen::VectorXcd half_map_eigenvalues;  // eig(DP) on a symmetric branch, else empty
  OrbitMeasures measures;
  bool stable = false;
  int newton_iterations = 0;
  double step = 0.0;        // arclength step that led here
  int label = 0;            // > 0 for labelled points (special points, user points, ends)
  std::string label_type;   // "fold", "pitchfork", ..., "user", "start", "end"
};

enum class SpecialPointType { fold, pitchfork, period_doubling, torus, zero, extremum, user, branch_point };
const char* to_string(SpecialPointType type);

// Why a branch ended (Ceres' termination type): callers branch on this, show Branch::stop_message.
enum class StopReason {
  none,                    // still being traced
  range_end,               // reached the lower or upper bound of the free parameter
  meets_symmetric_branch,  // an asymmetric branch reached the symmetric one at its pitchfork
  max_points,              // ContinuationSettings::max_points
  step_below_minimum,      // Newton failed even at ds_min
  start_not_converged,     // the start orbit did not converge at the start parameter
  singular_start,          // no tangent at the start point
  interrupted,             // ContinuationSettings::interrupt
  error,                   // an error the branch cannot go on from (a model that cannot be evaluated)
  closes_modulo_2pi,       // came back to its start shifted by a period of an angle state (docs/theory.md section 12)
  not_continued,           // not traced: another branch already ends on this pitchfork
  closed_curve,            // a pitchfork curve came back to its start (a closed curve, all of it traced)
};
const char* to_string(StopReason reason);  // "range_end", ...: the identifiers of manifest.json
std::optional<StopReason> parse_stop_reason(std::string_view text);
// The branch ended where it should (its range, the symmetric branch it joins, or its start shifted
// by 2 pi: the whole branch modulo its angle states has been traced; a closed curve); the others
// stopped early, for a numerical reason or by request.
bool is_regular_end(StopReason reason);

struct SpecialPoint {
  int label = 0;
  SpecialPointType type = SpecialPointType::fold;
  std::string observable;        // for zero and extremum
  int branch = 0;
  int index = 0;                 // position of the point in its branch's point list
  BranchPoint point;
  std::optional<bool> stable_before, stable_after;
  std::string criticality;       // pitchfork: "supercritical" or "subcritical" (from a probe of the new branch)
  std::string note;
  // Not a special point of its own: where an asymmetric branch meets the symmetric branch at
  // its pitchfork (the end of the branch).
  bool meets_symmetric_branch = false;
};

struct Branch {
  int id = 0;
  int parent = -1;        // branch it was switched from, or -1
  int parent_label = -1;  // label of the special point it starts at
  OrbitSymmetry symmetry = OrbitSymmetry::none;
  std::string parameter;  // the free parameter
  std::vector<BranchPoint> points;
  std::vector<SpecialPoint> special_points;
  StopReason stop = StopReason::none;
  std::string stop_message;  // the reason in words, with the numbers (files, progress lines)
};

}  // namespace swimcont
