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
#include "output/branch_table.hpp"  // formulation_name
#include "output/diagram_files.hpp"  // describe_orbit
#include "output/orbit_files.hpp"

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

// describe_orbit (the orbit keys of special_points.json and summary.json): output/diagram_files.hpp.

// The labelled orbits' files (profile_csv, profile_json, read_labelled_orbit): output/orbit_files.hpp.
inline StartOrbit load_labelled_orbit(const std::filesystem::path& folder, int64_t label, const Model& model,
                                      Eigen::VectorXd parameters, const std::set<std::string>& keep = {}) {
  return read_labelled_orbit(folder, label, model, std::move(parameters), keep);
}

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
