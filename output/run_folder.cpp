#include "output/run_folder.hpp"

#include <fstream>

namespace fs = std::filesystem;

namespace swimcont {

namespace {

using json = nlohmann::ordered_json;

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw OutputFormatError(file, 0, "is missing");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    // byte offset of the failure: a truncated file fails at its end
    throw OutputFormatError(file, 0, std::string("is not valid JSON (truncated?): ") + e.what());
  }
}

// The entries of special_points.json / user_points.json.
std::vector<SpecialPointRecord> read_points(const fs::path& file, const std::string& parameter) {
  const json list = read_json(file);
  if (!list.is_array()) throw OutputFormatError(file, 0, "is not a list of points");
  std::vector<SpecialPointRecord> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& e = list[i];
    const std::string where = "entry " + std::to_string(i);
    try {
      SpecialPointRecord r;
      r.label = e.at("label").get<int>();
      const std::string type = e.at("type").get<std::string>();
      const auto parsed = parse_special_point_type(type);
      if (!parsed) throw OutputFormatError(file, 0, where + ": unknown type '" + type + "'");
      r.type = *parsed;
      r.observable = e.value("observable", std::string());
      r.branch = e.at("branch").get<int>();
      r.parameter = e.at("parameters").at(parameter).get<double>();
      r.formulation = e.value("formulation", std::string("full")) == "symmetric" ? OrbitSymmetry::half_period
                                                                                : OrbitSymmetry::none;
      r.criticality = e.value("criticality", std::string());
      if (e.contains("stable_before") && e["stable_before"].is_boolean()) r.stable_before = e["stable_before"].get<bool>();
      if (e.contains("stable_after") && e["stable_after"].is_boolean()) r.stable_after = e["stable_after"].get<bool>();
      r.entry = e;
      out.push_back(std::move(r));
    } catch (const json::exception& x) {
      throw OutputFormatError(file, 0, where + " is not a special point: " + x.what());
    }
  }
  return out;
}

// The manifest's "branches" (continue), each field checked: an origin or a stop no swimcont
// writes, or branches out of order, is an OutputFormatError naming the branch.
std::vector<ManifestBranch> read_manifest_branches(const fs::path& file, const json& manifest) {
  std::vector<ManifestBranch> out;
  if (!manifest.contains("branches")) return out;
  if (!manifest["branches"].is_array()) throw OutputFormatError(file, 0, "its \"branches\" is not a list");
  for (const json& e : manifest["branches"]) {
    ManifestBranch b;
    try {
      b.id = e.at("id").get<int>();
      const std::string where = "branch " + std::to_string(b.id);
      b.formulation = e.at("formulation").get<std::string>() == "symmetric" ? OrbitSymmetry::half_period
                                                                            : OrbitSymmetry::none;
      if (!e.contains("origin"))
        throw OutputFormatError(file, 0, where + " does not say where it comes from (an older swimcont)");
      const std::string origin = e.at("origin").get<std::string>();
      const auto parsed_origin = parse_branch_origin(origin);
      if (!parsed_origin)
        throw OutputFormatError(file, 0, where + " has the origin '" + origin +
                                             "', which no swimcont writes (up, down, switch+, switch-)");
      b.origin = *parsed_origin;
      b.parent = e.at("parent").is_null() ? -1 : e.at("parent").get<int>();
      b.parent_label = e.at("parent_label").is_null() ? -1 : e.at("parent_label").get<int>();
      const auto stop = parse_stop_reason(e.value("stop", std::string()));
      if (!stop) throw OutputFormatError(file, 0, where + " does not say how it ended (an older swimcont?)");
      b.stop = *stop;
      b.stop_reason = e.at("stop_reason").get<std::string>();
      b.labels = e.at("labels").get<std::vector<int>>();
      b.points = e.at("points").get<size_t>();
    } catch (const json::exception& x) {
      throw OutputFormatError(file, 0, "branch entry " + std::to_string(out.size() + 1) + " is not a branch: " + x.what());
    }
    if (b.id != static_cast<int>(out.size()) + 1) throw OutputFormatError(file, 0, "numbers the branches out of order");
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::running: return "running";
    case RunStatus::completed: return "completed";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::failed: return "failed";
  }
  return "?";
}

std::optional<RunStatus> parse_run_status(std::string_view text) {
  for (RunStatus s : {RunStatus::running, RunStatus::completed, RunStatus::interrupted, RunStatus::failed})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

std::optional<SpecialPointType> parse_special_point_type(std::string_view text) {
  for (SpecialPointType t : {SpecialPointType::fold, SpecialPointType::pitchfork, SpecialPointType::period_doubling,
                             SpecialPointType::torus, SpecialPointType::zero, SpecialPointType::extremum,
                             SpecialPointType::user, SpecialPointType::branch_point})
    if (text == to_string(t)) return t;
  return std::nullopt;
}

RunFolder read_run_folder(const fs::path& folder) {
  RunFolder out;
  out.folder = folder;
  const fs::path manifest = folder / "manifest.json";
  out.manifest = read_json(manifest);
  try {
    out.command = out.manifest.at("command").get<std::string>();
    const std::string status = out.manifest.at("status").get<std::string>();
    const auto parsed = parse_run_status(status);
    if (!parsed) throw OutputFormatError(manifest, 0, "status '" + status + "' is not a run status");
    out.status = *parsed;
    out.message = out.manifest.value("message", std::string());
  } catch (const json::exception& e) {
    throw OutputFormatError(manifest, 0, std::string("is not a swimcont manifest: ") + e.what());
  }
  if (fs::exists(folder / "summary.json")) out.summary = read_json(folder / "summary.json");
  if (out.command == "continue") out.manifest_branches = read_manifest_branches(manifest, out.manifest);
  if (out.command == "continue" && fs::exists(folder / "branches.csv")) {
    out.branches = BranchTable::read(folder / "branches.csv");
    for (auto [file, list] : {std::pair{"special_points.json", &out.special_points},
                              std::pair{"user_points.json", &out.user_points}})
      if (fs::exists(folder / file)) *list = read_points(folder / file, out.branches->parameter);
  }
  return out;
}

}  // namespace swimcont
