#include "output/orbit_files.hpp"

#include "output/branch_table.hpp"  // formulation_name
#include "output/number_format.hpp"

#include <fstream>

namespace fs = std::filesystem;

namespace swimcont {

using json = nlohmann::ordered_json;


std::string profile_csv(const BranchPoint& pt, const Model& model) {
  const CollocationSystem& sys = *pt.system;
  const double T = model.period(pt.p);
  std::vector<std::string> cells{"s", "t"};
  for (const auto& s : model.state_names()) cells.push_back(s);
  std::string out = csv_line(cells);
  const int samples = std::max(200, 4 * sys.mesh().ntst() * sys.mesh().ncol());
  const int n = sys.state_dimension();
  // The rows as csv_line would join them, appended in place (no string per number).
  out.reserve(out.size() + static_cast<size_t>(samples + 1) * (n + 2) * 24);
  Eigen::VectorXd z(n);
  for (int k = 0; k <= samples; ++k) {
    const double s = static_cast<double>(k) / samples;
    sys.evaluate(pt.u, s, z.data());
    append_number(out, s);
    out += ',';
    append_number(out, T * s);
    for (int i = 0; i < n; ++i) {
      out += ',';
      append_number(out, z[i]);
    }
    out += '\n';
  }
  return out;
}

json profile_json(const BranchPoint& pt, const Model& model, int branch) {
  json j;
  j["label"] = pt.label;
  j["type"] = pt.label_type;
  j["branch"] = branch;
  j["model"] = model.name();
  j["formulation"] = formulation_name(pt.system->symmetry());
  j["ncol"] = pt.system->mesh().ncol();
  j["mesh"] = pt.system->mesh().points();
  j["unknowns"] = std::vector<double>(pt.u.data(), pt.u.data() + pt.u.size());
  // A rotating orbit's winding k, z(T) = z(0) + 2 pi k on the angle states (docs/theory.md
  // section 12); written only when nonzero, so the files of every other orbit are as before.
  if (pt.system->rotating()) {
    const Eigen::VectorXi& k = pt.system->winding();
    j["winding"] = std::vector<int>(k.data(), k.data() + k.size());
  }
  json params = json::object();
  for (int i = 0; i < model.parameter_count(); ++i) params[model.parameters()[i].name] = pt.p[i];
  j["parameters"] = params;
  return j;
}

Orbit read_labelled_orbit(const fs::path& folder, int64_t label, const Model& model, Eigen::VectorXd parameters,
                               const std::set<std::string>& keep) {
  const fs::path file = folder / "profiles" / ("label_" + std::to_string(label) + ".json");
  std::ifstream in(file);
  if (!in) throw Error("no labelled point " + std::to_string(label) + " in " + folder.string() + " (no " + file.string() + ")");
  Orbit s;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.contains("model") && j.at("model").get<std::string>() != model.name())
      throw Error(file.string() + " is an orbit of model '" + j.at("model").get<std::string>() + "', not of '" +
                  model.name() + "'");
    const std::vector<double> mesh = j.at("mesh").get<std::vector<double>>();
    const int ncol = j.at("ncol").get<int>();
    const bool half = j.at("formulation").get<std::string>() == "symmetric";
    const std::vector<double> u = j.at("unknowns").get<std::vector<double>>();
    for (auto it = j.at("parameters").begin(); it != j.at("parameters").end(); ++it) {
      const int i = model.parameter_index(it.key());
      if (!keep.count(it.key())) parameters[i] = it.value().get<double>();
    }
    Eigen::VectorXi winding;  // empty: not rotating
    if (j.contains("winding")) {
      const std::vector<int> k = j.at("winding").get<std::vector<int>>();
      winding = Eigen::Map<const Eigen::VectorXi>(k.data(), static_cast<Eigen::Index>(k.size()));
    }
    try {
      s.system = std::make_shared<CollocationSystem>(
          model, CollocationMesh(mesh, ncol), half ? OrbitSymmetry::half_period : OrbitSymmetry::none, winding);
    } catch (const Error& e) {
      throw Error(file.string() + ": " + e.what());
    }
    if (half && !model.symmetry_sign()) throw Error(file.string() + " is a symmetric orbit, but the model has no symmetry");
    if (static_cast<int>(u.size()) != s.system->size())
      throw Error(file.string() + " holds " + std::to_string(u.size()) + " unknowns, its mesh needs " +
                  std::to_string(s.system->size()));
    s.u = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
    if (!s.u.allFinite()) throw Error(file.string() + " holds unknowns that are not finite");
  } catch (const nlohmann::json::exception& e) {
    throw Error(file.string() + " is not a labelled point of `swimcont continue`: " + e.what());
  }
  s.parameters = parameters;
  return s;
}

}  // namespace swimcont
