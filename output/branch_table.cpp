#include "output/branch_table.hpp"

#include "continuation/continuation.hpp"  // orbit_norm
#include "core/orbit_observables.hpp"
#include "output/number_format.hpp"

#include <cmath>
#include <fstream>
#include <limits>

namespace swimcont {

namespace {

// The columns around the measures: 6 before them, 5 after.
constexpr size_t kLeadingColumns = 6, kTrailingColumns = 5;

std::string location(const std::filesystem::path& file, int line) {
  return line > 0 ? file.string() + ":" + std::to_string(line) : file.string();
}

}  // namespace

OutputFormatError::OutputFormatError(const std::filesystem::path& file, int line, const std::string& problem)
    : Error(location(file, line) + ": " + problem), file_(file), line_(line), problem_(problem) {}

const char* formulation_name(OrbitSymmetry symmetry) {
  return symmetry == OrbitSymmetry::half_period ? "symmetric" : "full";
}

BranchTable BranchTable::for_model(const Model& model, const std::string& parameter) {
  BranchTable t;
  t.parameter = parameter;
  t.measure_names = orbit_measure_names(model);
  return t;
}

std::vector<std::string> BranchTable::columns() const {
  std::vector<std::string> c = {"branch", "point", "label", "type", parameter, "norm"};
  c.insert(c.end(), measure_names.begin(), measure_names.end());
  for (const char* name : {"max_multiplier", "stable", "newton_iterations", "step", "formulation"}) c.emplace_back(name);
  return c;
}

double BranchTable::measure(const BranchRow& row, const std::string& name) const {
  for (size_t i = 0; i < measure_names.size() && i < row.measures.size(); ++i)
    if (measure_names[i] == name) return row.measures[i];
  return std::numeric_limits<double>::quiet_NaN();
}

BranchRow BranchTable::row_of(const BranchPoint& pt, int branch, int index, int parameter_index) const {
  BranchRow r;
  r.branch = branch;
  r.point = index;
  r.label = pt.label;
  r.type = pt.label_type;
  r.parameter = pt.p[parameter_index];
  r.norm = orbit_norm(*pt.system, pt.u);
  for (const auto& name : measure_names)
    r.measures.push_back(pt.measures.has(name) ? pt.measures.get(name) : std::numeric_limits<double>::quiet_NaN());
  r.max_multiplier = pt.multipliers.largest_modulus();
  r.stable = pt.stable;
  r.newton_iterations = pt.newton_iterations;
  r.step = pt.step;
  r.formulation = pt.system->symmetry();
  return r;
}

std::string BranchTable::csv_row(const BranchRow& r) const {
  std::vector<std::string> cells{std::to_string(r.branch), std::to_string(r.point), std::to_string(r.label), r.type,
                                 number_text(r.parameter), number_text(r.norm)};
  for (size_t i = 0; i < measure_names.size(); ++i)
    cells.push_back(number_text(i < r.measures.size() ? r.measures[i] : std::numeric_limits<double>::quiet_NaN()));
  cells.push_back(number_text(r.max_multiplier));
  cells.emplace_back(r.stable ? "1" : "0");
  cells.push_back(std::to_string(r.newton_iterations));
  cells.push_back(number_text(r.step));
  cells.emplace_back(formulation_name(r.formulation));
  return csv_line(cells);
}

std::string BranchTable::csv() const {
  std::string out = csv_line(columns());
  for (const BranchRow& r : rows) out += csv_row(r);
  return out;
}

BranchTable BranchTable::read(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw OutputFormatError(file, 0, "cannot be opened");
  std::string line;
  if (!std::getline(in, line)) throw OutputFormatError(file, 1, "is empty: no header line");
  const std::vector<std::string> header = split_csv(line);
  const std::vector<std::string> leading = {"branch", "point", "label", "type"};
  if (header.size() < kLeadingColumns + kTrailingColumns || !std::equal(leading.begin(), leading.end(), header.begin()) ||
      header[5] != "norm" || header[header.size() - 5] != "max_multiplier" || header.back() != "formulation")
    throw OutputFormatError(file, 1, "is not the header of a swimcont branch table (" + line + ")");
  BranchTable t;
  t.parameter = header[4];
  t.measure_names.assign(header.begin() + kLeadingColumns, header.end() - kTrailingColumns);
  if (t.columns() != header) throw OutputFormatError(file, 1, "is not the header of a swimcont branch table (" + line + ")");

  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() != header.size())
      throw OutputFormatError(file, number, "has " + std::to_string(cells.size()) + " cells, the header " +
                                                std::to_string(header.size()) + " (a truncated or edited file?)");
    auto integer = [&](size_t column) {
      const auto v = parse_integer(cells[column]);
      if (!v || *v < 0 || *v > std::numeric_limits<int>::max())
        throw OutputFormatError(file, number, "column " + header[column] + ": '" + cells[column] + "' is not a count");
      return static_cast<int>(*v);
    };
    auto real = [&](size_t column) {
      const auto v = parse_number(cells[column]);
      if (!v) throw OutputFormatError(file, number, "column " + header[column] + ": '" + cells[column] + "' is not a number");
      return *v;
    };
    BranchRow r;
    r.branch = integer(0);
    r.point = integer(1);
    r.label = integer(2);
    r.type = cells[3];
    r.parameter = real(4);
    r.norm = real(5);
    for (size_t i = 0; i < t.measure_names.size(); ++i) r.measures.push_back(real(kLeadingColumns + i));
    const size_t tail = header.size() - kTrailingColumns;
    r.max_multiplier = real(tail);
    if (cells[tail + 1] != "0" && cells[tail + 1] != "1")
      throw OutputFormatError(file, number, "column stable: '" + cells[tail + 1] + "' is neither 0 nor 1");
    r.stable = cells[tail + 1] == "1";
    r.newton_iterations = integer(tail + 2);
    r.step = real(tail + 3);
    const std::string& formulation = cells[tail + 4];
    if (formulation != "symmetric" && formulation != "full")
      throw OutputFormatError(file, number, "column formulation: '" + formulation + "' is neither symmetric nor full");
    r.formulation = formulation == "symmetric" ? OrbitSymmetry::half_period : OrbitSymmetry::none;
    t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace swimcont
