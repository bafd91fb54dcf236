// The output module (output/): the branch table's writer and reader agree byte for byte on a
// folder `swimcont continue` wrote, read_run_folder gives typed records of it, and a truncated,
// edited or foreign file is refused with its file and line.
#include "output/branch_table.hpp"
#include "output/diagram_files.hpp"
#include "output/number_format.hpp"
#include "output/run_folder.hpp"

#include "case4_setup.hpp"
#include "cli_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

namespace fs = std::filesystem;

namespace {

using namespace swimcont_test;
using swimcont::BranchTable;
using swimcont::OutputFormatError;

// The case-4 diagram of examples/case4_continue.yaml (under a second).
const std::string kCase4 =
    "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}\n"
    "continue:\n  parameter: omega\n  range: [0.085, 10]\n  scale: log\n  user_points: [2]\n"
    "  start: {symmetric: \"true\", transient_periods: 5}\n  mesh: {ntst: 50, ncol: 4}\noutput: out\n";

// One case-4 run for the whole suite (seconds under the sanitizers); each test reads it, and
// edits only copies in its own scratch folder.
class OutputFolderTest : public CliTest {
 protected:
  static void SetUpTestSuite() {
    run_folder_ = fs::temp_directory_path() / ("swimcont_output_test_" + std::to_string(::getpid()));
    fs::remove_all(run_folder_);
    fs::create_directories(run_folder_);
    std::ofstream(run_folder_ / "case4.yaml") << kCase4;
    const std::string command = "cd '" + run_folder_.string() + "' && '" + SWIMCONT_EXECUTABLE +
                                "' continue case4.yaml > log.txt 2>&1";
    status_ = std::system(command.c_str());
  }
  static void TearDownTestSuite() { fs::remove_all(run_folder_); }
  void SetUp() override {
    CliTest::SetUp();
    ASSERT_EQ(status_, 0) << read_file(run_folder_ / "log.txt");
    fs::copy(run_folder_ / "out", dir_ / "out", fs::copy_options::recursive);
  }
  // The branch table with its line `line` (1-based) replaced by `text`.
  fs::path edited_table(int line, const std::string& text) {
    std::ifstream in(dir_ / "out" / "branches.csv");
    std::string out, l;
    for (int i = 1; std::getline(in, l); ++i) out += (i == line ? text : l) + "\n";
    return write("edited.csv", out);
  }
  static inline fs::path run_folder_;
  static inline int status_ = -1;
};

TEST_F(OutputFolderTest, TheReaderReadsBackExactlyWhatTheWriterWrote) {
  const fs::path file = dir_ / "out" / "branches.csv";
  const BranchTable table = BranchTable::read(file);
  EXPECT_EQ(table.parameter, "omega");
  EXPECT_EQ(table.csv(), read_file(file));  // every number read back exactly, every cell in place
}

TEST_F(OutputFolderTest, ReadRunFolderGivesTypedRecords) {
  const swimcont::RunFolder run = swimcont::read_run_folder(dir_ / "out");
  EXPECT_EQ(run.command, "continue");
  EXPECT_EQ(run.status, swimcont::RunStatus::completed);
  ASSERT_TRUE(run.branches.has_value());
  const nlohmann::json manifest = read_json(dir_ / "out" / "manifest.json");
  size_t points = 0;
  for (const auto& b : manifest["branches"]) points += b["points"].get<size_t>();
  EXPECT_EQ(run.branches->rows.size(), points);
  // The manifest's branches, typed: the symmetric branch up and down, then the two switched ones
  // at the first pitchfork (their parent branch and label given).
  ASSERT_EQ(run.manifest_branches.size(), manifest["branches"].size());
  ASSERT_EQ(run.manifest_branches.size(), 4u);
  EXPECT_EQ(run.manifest_branches[0].origin, swimcont::BranchOrigin::up);
  EXPECT_EQ(run.manifest_branches[1].origin, swimcont::BranchOrigin::down);
  EXPECT_EQ(run.manifest_branches[2].origin, swimcont::BranchOrigin::switch_plus);
  EXPECT_EQ(run.manifest_branches[3].origin, swimcont::BranchOrigin::switch_minus);
  for (size_t i = 0; i < 4; ++i) {
    const swimcont::ManifestBranch& b = run.manifest_branches[i];
    EXPECT_EQ(b.id, static_cast<int>(i) + 1);
    EXPECT_EQ(b.points, manifest["branches"][i]["points"].get<size_t>());
    EXPECT_EQ(b.formulation, i < 2 ? swimcont::OrbitSymmetry::half_period : swimcont::OrbitSymmetry::none);
    EXPECT_TRUE(swimcont::is_regular_end(b.stop)) << b.stop_reason;
    EXPECT_EQ(b.parent, i < 2 ? -1 : 1);
  }
  int pitchforks = 0;
  for (const auto& sp : run.special_points)
    if (sp.type == swimcont::SpecialPointType::pitchfork && sp.formulation == swimcont::OrbitSymmetry::half_period) {
      ++pitchforks;
      EXPECT_EQ(sp.criticality, "supercritical");
      EXPECT_GT(sp.parameter, 1.0);
    }
  EXPECT_EQ(pitchforks, 2);
  ASSERT_FALSE(run.user_points.empty());
  for (const auto& u : run.user_points) {
    EXPECT_EQ(u.type, swimcont::SpecialPointType::user);
    EXPECT_EQ(u.parameter, 2.0);
  }
}

TEST_F(OutputFolderTest, ATruncatedRowIsRefusedAtItsLine) {
  std::string text = read_file(dir_ / "out" / "branches.csv");
  text.resize(text.size() - 40);  // the last row cut short, as a killed copy would leave it
  const fs::path file = write("truncated.csv", text);
  const int last = static_cast<int>(count_lines(text)) + 1;  // the cut row has no newline
  try {
    BranchTable::read(file);
    FAIL() << "read a truncated table";
  } catch (const OutputFormatError& e) {
    EXPECT_EQ(e.line(), last) << e.what();
    EXPECT_TRUE(contains(e.what(), file.string() + ":" + std::to_string(last) + ":")) << e.what();
  }
}

TEST_F(OutputFolderTest, ACellThatIsNotANumberIsRefusedWithItsColumn) {
  std::ifstream in(dir_ / "out" / "branches.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::vector<std::string> cells = swimcont::split_csv(row);
  cells[4] = "2.0x";
  std::string edited = swimcont::csv_line(cells);
  edited.pop_back();
  try {
    BranchTable::read(edited_table(2, edited));
    FAIL() << "read a parameter '2.0x'";
  } catch (const OutputFormatError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_TRUE(contains(e.problem(), "column omega: '2.0x' is not a number")) << e.what();
  }
}

TEST_F(OutputFolderTest, AForeignFileIsRefusedAtItsHeader) {
  const fs::path file = write("foreign.csv", "t,x,y\n0,1,2\n");
  try {
    BranchTable::read(file);
    FAIL() << "read another program's table";
  } catch (const OutputFormatError& e) {
    EXPECT_EQ(e.line(), 1);
  }
  // A manifest branch with an origin no swimcont writes.
  const std::string manifest = read_file(dir_ / "out" / "manifest.json");
  auto edited = nlohmann::ordered_json::parse(manifest);
  edited["branches"][1]["origin"] = "sideways";
  std::ofstream(dir_ / "out" / "manifest.json") << edited.dump(2);
  try {
    swimcont::read_run_folder(dir_ / "out");
    ADD_FAILURE() << "read a manifest with the origin 'sideways'";
  } catch (const OutputFormatError& e) {
    EXPECT_TRUE(contains(e.what(), "branch 2 has the origin 'sideways'")) << e.what();
  }
  std::ofstream(dir_ / "out" / "manifest.json") << manifest;
  EXPECT_NO_THROW(swimcont::read_run_folder(dir_ / "out"));
  fs::remove(dir_ / "out" / "manifest.json");
  EXPECT_THROW(swimcont::read_run_folder(dir_ / "out"), OutputFormatError);
}

// summary.json lists the special points of a type in the order of the free parameter; those
// equal in it to the location's accuracy (mirror images on two branches, 5e-9 apart) in the order
// of their labels, so their indices do not follow the last digits of the location.
TEST(DiagramSummary, PointsEqualInTheParameterComeInTheOrderOfTheirLabels) {
  const auto model = load_build_plugin("duffing");
  const std::string parameter = "omega";
  const BranchTable table = BranchTable::for_model(*model, parameter);
  const std::vector<swimcont::BranchRecord> branches;
  nlohmann::ordered_json specials = nlohmann::ordered_json::array();
  for (auto [label, omega] : {std::pair{5, 2.0}, std::pair{3, 2.0 + 4e-9}, std::pair{4, 1.0}, std::pair{2, 2.5}})
    specials.push_back({{"label", label}, {"branch", 1}, {"type", "fold"}, {"parameters", {{parameter, omega}}}});
  const nlohmann::ordered_json none = nlohmann::ordered_json::array();
  const swimcont::DiagramRecord record{*model, parameter, table, branches, specials, none, none};
  const auto summary = swimcont::diagram_summary_json(record, "completed");
  std::vector<int> labels;
  for (const auto& fold : summary.at("fold")) labels.push_back(fold.at("label").get<int>());
  EXPECT_EQ(labels, (std::vector<int>{4, 3, 5, 2}));
}

TEST(NumberFormat, NumbersReadBackExactly) {
  for (double v : {0.0, -0.0, 0.1, 1.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, -2.5})
    EXPECT_EQ(*swimcont::parse_number(swimcont::number_text(v)), v);
  EXPECT_TRUE(std::isnan(*swimcont::parse_number("nan")));
  EXPECT_EQ(*swimcont::parse_number("-inf"), -INFINITY);
  for (const char* bad : {"", "1,", "0x10", "1e", " 1", "1 "}) EXPECT_FALSE(swimcont::parse_number(bad)) << bad;
}

}  // namespace
