// The first orbit of a run that needs one (`continue`, `optimise`), as its YAML file asks:
//   start: {initial_state, transient_periods, symmetric, integrator}   a simulated transient,
//                                                                      refined by Newton on the
//                                                                      collocation equations
//   start: {run: FOLDER, label: K}     a labelled point of an earlier run's output
// and the files of labelled points every such run writes (profiles/label_<k>.csv for people and
// plots, profiles/label_<k>.json with the exact discretisation, read back by start.run/label
// and by `continue --resume`). Also the shared `start` and `mesh` option tables.
#pragma once

#include "apps/model_config.hpp"
#include "apps/options.hpp"
#include "continuation/branch.hpp"
#include "core/collocation.hpp"
#include "core/model.hpp"

#include <swimcont/swimcont.hpp>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <string_view>

namespace swimcont::app {

// A start orbit: the library's Orbit (include/swimcont/swimcont.hpp).
using StartOrbit = swimcont::Orbit;

// "symmetric" (half period) or "full": the formulation's name in every output file.
const char* symmetry_name(OrbitSymmetry s);

// The orbit at a labelled point: a table of z(s), t for people and plots...
std::string profile_csv(const BranchPoint& point, const Model& model);
// ...and its exact discretisation, to start a later run from it (or to resume this one).
nlohmann::ordered_json profile_json(const BranchPoint& point, const Model& model, int branch);

// The orbit's measures (d, V_bar, theta_bar, delta_theta, kappa, mean_phi, amplitude_phi, period,
// phase_difference, every measure by name), its multipliers (max_multiplier, multipliers as
// [re, im]), formulation and initial_state, added to `out`: the keys special_points.json,
// user_points.json and optimise's summary.json share.
void describe_orbit(nlohmann::ordered_json& out, const OrbitMeasures& measures, const FloquetMultipliers& multipliers,
                    const CollocationSystem& system, const Eigen::VectorXd& u);

// The full-period mesh of a half-period mesh: the same intervals repeated on [1/2, 1].
CollocationMesh doubled_mesh(const CollocationMesh& half);

// A labelled point of an output folder (profiles/label_<k>.json). Its parameters replace those
// of `parameters` except the ones named in `keep`. Throws Error saying why not.
StartOrbit load_labelled_orbit(const std::filesystem::path& folder, int64_t label, const Model& model,
                               Eigen::VectorXd parameters, const std::set<std::string>& keep = {});

// Start from start.run, start.label. The parameters given in model.parameters of this file win
// over the label's, except those named in from_label (continue's free parameter, optimise's
// variables), which are the label's. Mistakes fail at their key.
StartOrbit start_from_label(const ConfigSection& start, const ConfigSection& model_section, const Model& model,
                            const Eigen::VectorXd& parameters, const std::set<std::string>& from_label);

// Start from a simulated transient, refined by Newton on the collocation equations of
// `mesh_section`'s mesh; symmetric: auto follows a symmetric start on half a period.
StartOrbit start_from_simulation(const ConfigSection& start, const ConfigSection& mesh_section, const Model& model,
                                 const Eigen::VectorXd& parameters, const IntegratorOptions& integrator);

// Refuses, with one error at model.parameters.<frequency> (or at `periods_key` of `section` when
// the end time overflows), a time grid of `periods` periods of `samples` outputs each that
// double precision cannot compute (core/simulation.hpp, check_time_grid).
void check_time_grid_at(const ConfigSection& section, std::string_view periods_key, const Model& model,
                        const Eigen::VectorXd& parameters, double periods, double samples);

// The `start` table, and the `mesh` table (continuation: with adapt_every, the steps between
// mesh checks along a branch).
std::shared_ptr<const OptionTable> start_section_table();
std::shared_ptr<const OptionTable> mesh_section_table(bool continuation);
// mesh.max_ntst, by default 400 or ntst if that is larger.
long long max_ntst_of(const ConfigSection& mesh);

}  // namespace swimcont::app
