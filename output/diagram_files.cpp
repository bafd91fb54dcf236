#include "output/diagram_files.hpp"

#include "output/number_format.hpp"

#include <algorithm>
#include <cmath>

namespace swimcont {

using json = nlohmann::ordered_json;

void describe_orbit(json& j, const OrbitMeasures& m, const FloquetMultipliers& multipliers,
                    const CollocationSystem& system, const Eigen::VectorXd& u) {
  for (const char* name : {"d", "V_bar", "theta_bar", "delta_theta", "kappa"})
    if (m.has(name)) j[name] = number_or_null(m.get(name));
  j["mean_phi"] = to_vector(m.mean_state);
  j["amplitude_phi"] = to_vector(m.amplitude_state);
  j["period"] = m.get("period");
  if (m.has("phase_difference")) j["phase_difference"] = m.get("phase_difference");
  json others = json::object();
  for (size_t i = 0; i < m.names.size(); ++i) others[m.names[i]] = number_or_null(m.values[i]);
  j["measures"] = others;
  j["max_multiplier"] = multipliers.largest_modulus();
  json mult = json::array();
  for (Eigen::Index i = 0; i < multipliers.values.size(); ++i)
    mult.push_back({multipliers.values[i].real(), multipliers.values[i].imag()});
  j["multipliers"] = mult;
  j["formulation"] = formulation_name(system.symmetry());
  j["initial_state"] = to_vector(system.evaluate(u, 0.0));
}

json special_point_json(const SpecialPoint& sp, const Model& model, const std::string& parameter) {
  json j;
  j["label"] = sp.label;
  j["type"] = to_string(sp.type);
  if (sp.type == SpecialPointType::zero || sp.type == SpecialPointType::extremum) j["observable"] = sp.observable;
  j["branch"] = sp.branch;
  j["parameters"] = {{parameter, sp.point.p[model.parameter_index(parameter)]}};
  if (sp.stable_before) j["stable_before"] = *sp.stable_before;
  if (sp.stable_after) j["stable_after"] = *sp.stable_after;
  j["stable"] = sp.point.stable;
  if (!sp.criticality.empty()) j["criticality"] = sp.criticality;
  describe_orbit(j, sp.point.measures, sp.point.multipliers, *sp.point.system, sp.point.u);
  if (!sp.note.empty()) j["note"] = sp.note;
  return j;
}

namespace {

// The special points in the order of the free parameter. Points equal in it to the location's
// accuracy (relative 1e-7: mirror images, such as the folds of two branches switched at one
// pitchfork, located 5e-9 apart) keep the order of their labels, so that their indices in the
// summary do not depend on the last digits of the location.
void sort_by_parameter(std::vector<json>& points, const std::string& parameter) {
  auto value = [&parameter](const json& p) { return p["parameters"][parameter].get<double>(); };
  std::stable_sort(points.begin(), points.end(), [&](const json& a, const json& b) { return value(a) < value(b); });
  for (auto first = points.begin(); first != points.end();) {
    const double tie = 1e-7 * std::max(1.0, std::abs(value(*first)));
    auto last = first;
    while (last != points.end() && value(*last) - value(*first) <= tie) ++last;
    std::stable_sort(first, last, [](const json& a, const json& b) { return a["label"] < b["label"]; });
    first = last;
  }
}

}  // namespace

// summary.json: the special points grouped by type (zeros and extrema also by observable),
// each group sorted by the free parameter; each branch's stop reason; the status.
json diagram_summary_json(const DiagramRecord& r, const std::string& status) {
  const std::string& parameter = r.parameter;
  const BranchTable& table = r.table;
  const auto& branches = r.branches;
  std::vector<json> all;
  for (const auto& list : {&r.specials, &r.users})
    for (const auto& s : *list) all.push_back(s);
  sort_by_parameter(all, parameter);
  json s;
  s["parameter"] = parameter;
  s["status"] = status;
  s["branches"] = branches.size();
  json counts = json::object();
  for (auto type : {SpecialPointType::fold, SpecialPointType::pitchfork, SpecialPointType::period_doubling,
                    SpecialPointType::torus, SpecialPointType::zero, SpecialPointType::extremum,
                    SpecialPointType::user, SpecialPointType::branch_point})
    counts[to_string(type)] = 0;
  json grouped = json::object();
  for (const json& sp : all) {
    const std::string type = sp["type"].get<std::string>();
    counts[type] = counts[type].get<int>() + 1;
    json e;
    e["label"] = sp["label"];
    e["branch"] = sp["branch"];
    e[parameter] = sp["parameters"][parameter];
    for (const char* key : {"criticality", "stable_before", "stable_after", "note", "d", "V_bar", "delta_theta",
                            "kappa", "mean_phi", "initial_state", "formulation"})
      if (sp.contains(key)) e[key] = sp[key];
    if (type == "zero" || type == "extremum")
      grouped[type][sp["observable"].get<std::string>()].push_back(e);
    else
      grouped[type].push_back(e);
  }
  s["counts"] = counts;
  s.update(grouped);
  json stops = json::array(), early = json::array();
  for (const auto& b : branches) {
    stops.push_back(b.stop_reason);
    if (!is_regular_end(b.stop))
      early.push_back({{"branch", b.id}, {"stop", to_string(b.stop)}, {"stop_reason", b.stop_reason}});
  }
  s["stop_reasons"] = stops;
  s["stopped_early"] = early;
  if (!r.curves.empty()) s["pitchfork_curves"] = r.curves;
  // The last point of each branch, in branch order: where it ended and what the orbit is there.
  json ends = json::array();
  for (const auto& b : branches) {
    if (b.rows.empty()) continue;
    const BranchRow& row = b.rows.back();
    const auto& names = table.measure_names;
    auto cell = [&](const std::string& name) -> json {
      if (std::find(names.begin(), names.end(), name) == names.end()) return nullptr;
      return number_or_null(table.measure(row, name));
    };
    json e;
    e["branch"] = b.id;
    e["label"] = row.label;
    e[parameter] = row.parameter;
    e["stable"] = row.stable;
    e["stop_reason"] = b.stop_reason;
    for (const char* name : {"d", "V_bar", "delta_theta", "kappa"})
      if (std::find(names.begin(), names.end(), name) != names.end()) e[name] = cell(name);
    json mean = json::array();
    for (const auto& state : r.model.state_names()) mean.push_back(cell("mean_" + state));
    e["mean_phi"] = mean;
    e["max_multiplier"] = number_or_null(row.max_multiplier);
    e["formulation"] = b.formulation;
    ends.push_back(e);
  }
  s["ends"] = ends;
  return s;
}

json manifest_branches_json(const std::vector<BranchRecord>& branches) {
  json out = json::array();
  for (const auto& b : branches) {
    json e;
    e["id"] = b.id;
    e["formulation"] = b.formulation;
    e["origin"] = b.origin;
    e["parent"] = b.parent > 0 ? json(b.parent) : json(nullptr);
    e["parent_label"] = b.parent_label > 0 ? json(b.parent_label) : json(nullptr);
    std::vector<int> children;
    for (const auto& c : branches)
      if (c.parent == b.id) children.push_back(c.id);
    e["children"] = children;
    e["points"] = b.rows.size();
    e["stop"] = to_string(b.stop);
    e["stop_reason"] = b.stop_reason;
    e["labels"] = b.labels;
    out.push_back(e);
  }
  return out;
}

std::string pitchfork_curves_csv(const std::vector<FollowedCurve>& curves, const Model& model,
                                 const PitchforkCurveSettings& f) {
  const int first = model.parameter_index(f.first), second = model.parameter_index(f.second);
  std::string csv = "curve,from_label,direction,point," + f.first + "," + f.second + ",test\n";
  for (size_t c = 0; c < curves.size(); ++c) {
    const auto& points = curves[c].curve.points;
    for (size_t i = 0; i < points.size(); ++i)
      csv += std::to_string(c + 1) + "," + std::to_string(curves[c].from_label) + "," +
             std::to_string(curves[c].direction) + "," + std::to_string(i) + "," + number_text(points[i].p[first]) +
             "," + number_text(points[i].p[second]) + "," + number_text(points[i].test) + "\n";
  }
  return csv;
}

json pitchfork_curves_json(const std::vector<FollowedCurve>& curves, const Model& model,
                           const PitchforkCurveSettings& f) {
  const int first = model.parameter_index(f.first), second = model.parameter_index(f.second);
  json described = json::array();
  for (size_t c = 0; c < curves.size(); ++c) {
    const auto& points = curves[c].curve.points;
    json d;
    d["curve"] = c + 1;
    d["from_label"] = curves[c].from_label;
    d["direction"] = curves[c].direction;
    d["points"] = points.size();
    d["stop"] = to_string(curves[c].curve.stop);
    d["stop_reason"] = curves[c].curve.stop_message;
    if (!points.empty()) {
      auto extreme = [&](bool largest) {
        const auto it = std::max_element(points.begin(), points.end(), [&](const auto& a, const auto& b) {
          return largest ? a.p[second] < b.p[second] : a.p[second] > b.p[second];
        });
        return json{{f.second, it->p[second]}, {f.first, it->p[first]}};
      };
      d["largest_" + f.second] = extreme(true);
      d["smallest_" + f.second] = extreme(false);
    }
    json turns = json::array();  // the tip: where the two pitchforks of a run in `first` meet
    for (const auto& p : curves[c].curve.turning_points) turns.push_back({{f.second, p[second]}, {f.first, p[first]}});
    d["turning_points"] = turns;
    described.push_back(d);
  }
  return described;
}

}  // namespace swimcont
