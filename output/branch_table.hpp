// branches.csv: one row per point of every branch of a `continue` run, as typed rows. The one
// writer and the one reader of the file (docs/user-guide.md gives its columns):
//   branch, point, label, type, <parameter>, norm, <every orbit measure>, max_multiplier,
//   stable, newton_iterations, step, formulation
#pragma once

#include "continuation/branch.hpp"
#include "core/errors.hpp"
#include "core/model.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace swimcont {

// A file of an output folder that is not what its writer writes (truncated, edited, another
// program's): the file, the line (1-based; 0 for the file as a whole) and what is wrong.
class OutputFormatError : public Error {
 public:
  OutputFormatError(const std::filesystem::path& file, int line, const std::string& problem);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  int line_;
  std::string problem_;
};

// "symmetric" (half period) or "full": the formulation's name in every output file.
const char* formulation_name(OrbitSymmetry symmetry);

struct BranchRow {
  int branch = 0;
  int point = 0;            // index along its branch, from 0
  int label = 0;            // > 0 for labelled points (profiles/label_<k>.json holds the orbit)
  std::string type;         // the label's type ("start", "end", "fold", "user", ...) or empty
  double parameter = 0.0;   // the free parameter
  double norm = 0.0;        // orbit_norm
  std::vector<double> measures;  // in BranchTable::measure_names order (NaN: not defined there)
  double max_multiplier = 0.0;
  bool stable = false;
  int newton_iterations = 0;
  double step = 0.0;
  OrbitSymmetry formulation = OrbitSymmetry::none;
};

struct BranchTable {
  std::string parameter;                   // the free parameter's name (its column's header)
  std::vector<std::string> measure_names;  // orbit_measure_names(model)
  std::vector<BranchRow> rows;

  // A table for continuation of `model` in `parameter` (no rows yet).
  static BranchTable for_model(const Model& model, const std::string& parameter);
  std::vector<std::string> columns() const;
  // The measure's value in a row; NaN when the table has no such measure.
  double measure(const BranchRow& row, const std::string& name) const;
  // The row of a branch point (its measures by name, its norm computed from its orbit).
  BranchRow row_of(const BranchPoint& point, int branch, int index, int parameter_index) const;

  std::string csv() const;                    // header and every row
  std::string csv_row(const BranchRow& row) const;
  // Reads a branches.csv. Throws OutputFormatError naming the line for a header or a row that is
  // not the writer's (other columns, a missing or extra cell, a cell that is not a number).
  static BranchTable read(const std::filesystem::path& file);
};

}  // namespace swimcont
