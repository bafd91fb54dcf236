// The files of a labelled orbit, profiles/label_<k>.csv (z(s) and t, for people and plots) and
// profiles/label_<k>.json (the exact discretisation: mesh, NCOL, formulation, unknowns,
// parameters), written by every run that labels points and read back to start a later run from
// one (`start: {run, label}`) or to resume a run.
#pragma once

#include "continuation/branch.hpp"
#include "core/collocation.hpp"
#include "core/model.hpp"

#include <swimcont/swimcont.hpp>  // Orbit

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

namespace swimcont {

// The orbit at a labelled point: a table of z(s), t for people and plots...
std::string profile_csv(const BranchPoint& point, const Model& model);
// ...and its exact discretisation, to start a later run from it (or to resume this one).
nlohmann::ordered_json profile_json(const BranchPoint& point, const Model& model, int branch);

// A labelled point of an output folder (profiles/label_<k>.json). Its parameters replace those
// of `parameters` except the ones named in `keep`. Throws Error saying why not.
Orbit read_labelled_orbit(const std::filesystem::path& folder, int64_t label, const Model& model,
                          Eigen::VectorXd parameters, const std::set<std::string>& keep = {});

}  // namespace swimcont
