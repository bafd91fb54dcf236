// The reader of a whole output folder, as the command line writes it (docs/user-guide.md:
// manifest.json, summary.json, and for `continue` branches.csv, special_points.json,
// user_points.json, profiles/): the same typed records for the Python module, `plot` and any
// program that reads a finished (or interrupted) run.
#pragma once

#include "continuation/branch.hpp"
#include "output/branch_table.hpp"

#include <swimcont/diagram_run.hpp>  // BranchOrigin

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swimcont {

// How a run stands, as its manifest says ("status"). A run whose manifest says "running" but
// whose process is gone was killed without the chance to say so.
enum class RunStatus { running, completed, interrupted, failed };
const char* to_string(RunStatus status);
std::optional<RunStatus> parse_run_status(std::string_view text);

std::optional<SpecialPointType> parse_special_point_type(std::string_view text);

// One entry of special_points.json or user_points.json: the fields a program branches on,
// typed, and the whole entry (every measure, the multipliers, the initial state) beside them.
struct SpecialPointRecord {
  int label = 0;
  SpecialPointType type = SpecialPointType::fold;
  std::string observable;  // for zero and extremum
  int branch = 0;
  double parameter = 0.0;  // the free parameter's value
  OrbitSymmetry formulation = OrbitSymmetry::none;
  std::string criticality;  // pitchforks: "supercritical", "subcritical", "unknown" or empty
  std::optional<bool> stable_before, stable_after;
  nlohmann::ordered_json entry;
};

// A branch as a continue run's manifest lists it ("branches"): the record --resume trusts (the
// manifest is written after the tables, so it says how many rows of each branch are saved).
struct ManifestBranch {
  int id = 0;
  OrbitSymmetry formulation = OrbitSymmetry::none;  // "symmetric": half_period, "full": none
  BranchOrigin origin = BranchOrigin::up;
  int parent = -1, parent_label = -1;  // -1: from the start
  StopReason stop = StopReason::none;
  std::string stop_reason;  // in words
  std::vector<int> labels;
  size_t points = 0;  // its saved rows of branches.csv
};

struct RunFolder {
  std::filesystem::path folder;
  std::string command;          // "simulate", "continue", "optimise", ...
  RunStatus status = RunStatus::running;
  std::string message;          // why, when interrupted or failed
  nlohmann::ordered_json manifest;
  nlohmann::ordered_json summary;  // null when the run wrote none
  // continue: the branch table and the special and user points (empty for other commands).
  std::optional<BranchTable> branches;
  std::vector<SpecialPointRecord> special_points, user_points;
  // continue: the manifest's branches, numbered 1, 2, ... in order (empty when it lists none:
  // the run ended before it saved one).
  std::vector<ManifestBranch> manifest_branches;
};

// Reads an output folder. Throws OutputFormatError naming the file (and the line, for a CSV
// table) when a file is missing, truncated or not swimcont's.
RunFolder read_run_folder(const std::filesystem::path& folder);

}  // namespace swimcont
