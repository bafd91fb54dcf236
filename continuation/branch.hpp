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

struct SpecialPoint {
  int label = 0;
  SpecialPointType type = SpecialPointType::fold;
  std::string observable;        // for zero and extremum
  int branch = 0;
  int index = 0;                 // position of the point in its branch's point list
  BranchPoint point;
  std::optional<bool> stable_before, stable_after;
  std::string criticality;       // pitchfork: "supercritical" or "subcritical" (from a probe of the new branch)
  Eigen::VectorXd critical_vector;  // pitchfork: the symmetry-breaking null vector (full-period unknowns)
  std::shared_ptr<const CollocationSystem> critical_system;  // its discretisation
  std::string note;
};

struct Branch {
  int id = 0;
  int parent = -1;        // branch it was switched from, or -1
  int parent_label = -1;  // label of the special point it starts at
  OrbitSymmetry symmetry = OrbitSymmetry::none;
  std::string parameter;  // the free parameter
  std::vector<BranchPoint> points;
  std::vector<SpecialPoint> special_points;
  std::string stop_reason;
};

}  // namespace swimcont
