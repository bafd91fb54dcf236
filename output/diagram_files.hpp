// The JSON files of a `continue` run's output folder (special_points.json, user_points.json,
// summary.json, and the "branches" of its manifest.json), built in one place from the run's
// record: the branches as branches.csv has them (BranchTable rows), the special points as
// special_points.json lists them. The command line writes them after every job (its checkpoint)
// and reads them back to resume; read_run_folder (run_folder.hpp) reads them as typed records.
#pragma once

#include "continuation/branch.hpp"
#include "core/collocation.hpp"
#include "core/floquet.hpp"
#include "core/model.hpp"
#include "core/orbit_observables.hpp"
#include "output/branch_table.hpp"

#include <swimcont/swimcont.hpp>  // FollowedCurve

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace swimcont {

// One branch of the run's record: its points as branches.csv rows, where it comes from, how it ended.
struct BranchRecord {
  int id = 0;
  std::string formulation;   // "symmetric" (half period) or "full"
  std::string origin;        // "up" or "down" from the start, "switch+" or "switch-" at a pitchfork
  int parent = -1, parent_label = -1;
  std::vector<BranchRow> rows;  // its points, as branches.csv has them
  StopReason stop = StopReason::none;
  std::string stop_reason;  // in words (Branch::stop_message), as the files say it
  std::vector<int> labels;
};

// What the summary is made of.
struct DiagramRecord {
  const Model& model;
  const std::string& parameter;  // the free parameter
  const BranchTable& table;      // the columns of branches.csv
  const std::vector<BranchRecord>& branches;
  const nlohmann::ordered_json& specials;  // special_points.json's entries
  const nlohmann::ordered_json& users;     // user_points.json's entries
  const nlohmann::ordered_json& curves;    // the pitchfork curves as the summary gives them
};

// The orbit's measures (d, V_bar, theta_bar, delta_theta, kappa, mean_phi, amplitude_phi, period,
// phase_difference, every measure by name), its multipliers (max_multiplier, multipliers as
// [re, im]), formulation and initial_state, added to `out`: the keys special_points.json,
// user_points.json and optimise's summary.json share.
void describe_orbit(nlohmann::ordered_json& out, const OrbitMeasures& measures, const FloquetMultipliers& multipliers,
                    const CollocationSystem& system, const Eigen::VectorXd& u);

// A special or user point as special_points.json and user_points.json record it.
nlohmann::ordered_json special_point_json(const SpecialPoint& sp, const Model& model, const std::string& parameter);

// summary.json: the special points grouped by type (zeros and extrema also by observable), each
// group sorted by the free parameter; each branch's stop reason and end; the run's status.
nlohmann::ordered_json diagram_summary_json(const DiagramRecord& record, const std::string& status);

// manifest.json's "branches": id, formulation, origin, parent and children, points, stop, labels.
nlohmann::ordered_json manifest_branches_json(const std::vector<BranchRecord>& branches);

// pitchfork_curves.csv: curve, from_label, direction, point, the two parameters, the test value.
std::string pitchfork_curves_csv(const std::vector<FollowedCurve>& curves, const Model& model,
                                 const PitchforkCurveSettings& settings);
// The curves as summary.json's "pitchfork_curves" gives them: each curve's start, points, stop
// reason, extent in the second parameter and turning points.
nlohmann::ordered_json pitchfork_curves_json(const std::vector<FollowedCurve>& curves, const Model& model,
                                             const PitchforkCurveSettings& settings);

}  // namespace swimcont
