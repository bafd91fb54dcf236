// The option tables and configuration validation (apps/options.hpp, apps/model_config.hpp):
// every kind of mistake gives one ConfigError at the right file, line, column and key path.
#include "apps/command.hpp"
#include "apps/continue_command.hpp"
#include "apps/model_config.hpp"
#include "apps/options.hpp"
#include "apps/simulate_command.hpp"
#include "core/errors.hpp"
#include "core/settings_rules.hpp"

#include <swimcont/swimcont.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include <fstream>
#include <set>
#include <sstream>

namespace swimcont::app {
namespace {

const PluginLoader& build_tree_loader() {
  static const PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return loader;
}

ConfigSection validate_text(const std::string& yaml, const ValidationContext& context = {}) {
  return validate_config(ConfigDocument::parse(yaml, "case.yaml"), simulate_config_table(), context);
}

// The ConfigError a text raises (the test fails if it raises none).
ConfigError error_of(const std::string& yaml, const ValidationContext& context = {}) {
  try {
    validate_text(yaml, context);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return ConfigError("", YAML::Mark::null_mark(), "", "");
}

// Loads the model section as a command would (table validation, then the plugin's own checks).
ConfigError model_error_of(const std::string& yaml) {
  try {
    const ConfigSection root = validate_text(yaml);
    load_model(root.section("model"), std::nullopt, build_tree_loader());
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return ConfigError("", YAML::Mark::null_mark(), "", "");
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const std::string kValid = "model:\n  plugin: duffing\nsimulate:\n  periods: 10\noutput: out\n";

TEST(ConfigValidation, ValidFileReadsValuesAndDefaults) {
  const ConfigSection root = validate_text(kValid);
  const ConfigSection sim = root.section("simulate");
  EXPECT_EQ(sim.integer("periods"), 10);
  EXPECT_TRUE(sim.given("periods"));
  EXPECT_FALSE(sim.given("tolerance"));
  // Defaults come from the table.
  EXPECT_EQ(sim.real("tolerance"), 1e-9);
  EXPECT_TRUE(sim.boolean("until_converged"));
  EXPECT_EQ(sim.integer("samples_per_period"), 100);
  EXPECT_EQ(sim.section("integrator").real("relative_tolerance"), IntegratorOptions{}.relative_tolerance);
  EXPECT_EQ(root.string("output"), "out");
  // The resolved section has every key, defaults filled in.
  const auto resolved = root.resolved();
  EXPECT_EQ(resolved["simulate"]["periods"], 10);
  EXPECT_EQ(resolved["simulate"]["tolerance"], 1e-9);
  EXPECT_EQ(resolved["simulate"]["integrator"]["max_steps"], IntegratorOptions{}.max_steps);
}

TEST(ConfigValidation, MessageHasFileLineColumnAndKeyPath) {
  const ConfigError e = error_of("model:\n  plugin: duffing\nsimulate:\n  period: 10\noutput: out\n");
  EXPECT_EQ(std::string(e.what()), "case.yaml:4:3: key 'simulate.period': unknown key; did you mean 'simulate.periods'?");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.column(), 3);
  EXPECT_EQ(e.key_path(), "simulate.period");
}

TEST(ConfigValidation, UnknownKeyWithoutCloseMatchListsTheKeys) {
  const ConfigError e = error_of("model:\n  plugin: duffing\nsimulate:\n  banana: 1\noutput: out\n");
  EXPECT_EQ(e.key_path(), "simulate.banana");
  EXPECT_TRUE(contains(e.problem(), "periods")) << e.what();
  EXPECT_TRUE(contains(e.problem(), "initial_state")) << e.what();
}

TEST(ConfigValidation, UnknownTopLevelSectionSuggestsTheRightOne) {
  const ConfigError e = error_of("model:\n  plugin: duffing\nsimulat:\n  periods: 3\noutput: out\n");
  EXPECT_EQ(e.key_path(), "simulat");
  EXPECT_TRUE(contains(e.problem(), "did you mean 'simulate'?")) << e.what();
  EXPECT_EQ(e.line(), 3);
}

TEST(ConfigValidation, SectionOfAnotherCommandIsExplained) {
  ValidationContext context;
  context.foreign_keys["continue"] = "section 'continue' belongs to `swimcont continue`";
  const ConfigError e = error_of("model:\n  plugin: duffing\ncontinue: {}\noutput: out\n", context);
  EXPECT_TRUE(contains(e.problem(), "swimcont continue")) << e.what();
}

TEST(ConfigValidation, WrongTypes) {
  struct Case {
    std::string line, key, problem;
  };
  const std::vector<Case> cases = {
      {"  periods: [1, 2]", "simulate.periods", "expected an integer, got a list"},
      {"  periods: 2.5", "simulate.periods", "expected an integer, got '2.5'"},
      {"  until_converged: maybe", "simulate.until_converged", "expected a boolean"},
      {"  tolerance: \"1e-9\"", "simulate.tolerance", "quoted string"},
      {"  tolerance: {a: 1}", "simulate.tolerance", "got a map"},
      {"  initial_state: 3", "simulate.initial_state", "expected a list of numbers"},
      {"  initial_state: [1, x]", "simulate.initial_state[1]", "expected a number, got 'x'"},
      {"  integrator: 5", "simulate.integrator", "expected a section"},
      {"  periods:", "simulate.periods", "got nothing"},
  };
  for (const auto& c : cases) {
    const ConfigError e = error_of("model:\n  plugin: duffing\nsimulate:\n" + c.line + "\noutput: out\n");
    EXPECT_EQ(e.key_path(), c.key) << c.line;
    EXPECT_TRUE(contains(e.problem(), c.problem)) << c.line << " -> " << e.what();
    EXPECT_EQ(e.line(), 4) << c.line;
  }
}

TEST(ConfigValidation, OutOfRangeValuesPointAtTheValue) {
  const ConfigError e = error_of("model:\n  plugin: duffing\nsimulate:\n  periods: -5\noutput: out\n");
  EXPECT_EQ(e.key_path(), "simulate.periods");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.column(), 12);  // the value, not the key
  EXPECT_TRUE(contains(e.problem(), "got -5")) << e.what();
  const ConfigError t = error_of("model:\n  plugin: duffing\nsimulate:\n  tolerance: 0\noutput: out\n");
  EXPECT_TRUE(contains(t.problem(), "greater than 0")) << t.what();
  const ConfigError s = error_of(
      "model:\n  plugin: duffing\nsimulate:\n  integrator: {relative_tolerance: 2}\noutput: out\n");
  EXPECT_EQ(s.key_path(), "simulate.integrator.relative_tolerance");
  const ConfigError n = error_of("model:\n  plugin: duffing\nsimulate:\n  initial_state: [0, .nan]\noutput: out\n");
  EXPECT_TRUE(contains(n.problem(), "finite")) << n.what();
}

TEST(ConfigValidation, MissingRequiredKeys) {
  const ConfigError no_model = error_of("simulate:\n  periods: 3\noutput: out\n");
  EXPECT_EQ(no_model.key_path(), "model");
  EXPECT_TRUE(contains(no_model.problem(), "required key is missing")) << no_model.what();
  EXPECT_EQ(no_model.line(), 1);
  const ConfigError no_plugin = error_of("output: out\nmodel:\n  parameters: {omega: 1}\n");
  EXPECT_EQ(no_plugin.key_path(), "model.plugin");
  EXPECT_EQ(no_plugin.line(), 3);  // the model section's place
  const ConfigError no_output = error_of("model: {plugin: duffing}\n");
  EXPECT_EQ(no_output.key_path(), "output");
  // The command line can provide a required key instead (--output, --plugin-file).
  ValidationContext context;
  context.provided_elsewhere = {"output"};
  EXPECT_NO_THROW(validate_text("model: {plugin: duffing}\n", context));
}

TEST(ConfigValidation, DuplicateKeysAndBadDocuments) {
  const ConfigError dup = error_of("model:\n  plugin: duffing\n  plugin: nlink\noutput: out\n");
  EXPECT_EQ(dup.key_path(), "model.plugin");
  EXPECT_TRUE(contains(dup.problem(), "duplicate key (first given at line 2)")) << dup.what();
  const ConfigError list = error_of("- 1\n- 2\n");
  EXPECT_TRUE(contains(list.problem(), "must be a map of sections")) << list.what();
  try {
    ConfigDocument::parse("model: {plugin: duffing\n", "broken.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "broken.yaml:")) << e.what();
    EXPECT_TRUE(contains(e.problem(), "YAML syntax error")) << e.what();
    EXPECT_GT(e.line(), 0);
  }
  try {
    ConfigDocument::load("/nonexistent/config.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "/nonexistent/config.yaml: no such configuration file")) << e.what();
  }
}

TEST(ConfigValidation, FileThatIsNotUtf8IsRefusedWithThePlace) {
  // A Latin-1 "e acute" in a comment on line 2 (found by the fuzzer: it reached the manifest).
  try {
    ConfigDocument::parse("model:\n  plugin: duffing # caf\xe9\n", "latin1.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 24);
    EXPECT_TRUE(contains(e.problem(), "not valid UTF-8 (byte 0xE9)")) << e.what();
  }
  // Valid multi-byte text (a Greek omega) is fine; an overlong encoding or a surrogate is not.
  EXPECT_NO_THROW(ConfigDocument::parse("# \xcf\x89 = 2\nmodel: {}\n", "utf8.yaml"));
  EXPECT_THROW(ConfigDocument::parse("# \xc0\xaf\n", "overlong.yaml"), ConfigError);
  EXPECT_THROW(ConfigDocument::parse("# \xed\xa0\x80\n", "surrogate.yaml"), ConfigError);
  EXPECT_THROW(ConfigDocument::parse("# \xcf", "truncated.yaml"), ConfigError);
}

TEST(ConfigValidation, IntegersMayBeWrittenAsIntegralReals) {
  const ConfigSection root = validate_text("model:\n  plugin: duffing\nsimulate:\n  periods: 1e3\noutput: out\n");
  EXPECT_EQ(root.section("simulate").integer("periods"), 1000);
}

TEST(ConfigValidation, EmptySectionMeansDefaults) {
  const ConfigSection root = validate_text("model:\n  plugin: duffing\nsimulate:\noutput: out\n");
  EXPECT_EQ(root.section("simulate").integer("periods"), 200);
}

// A list of names: a YAML list or one string of names, each checked, none twice.
std::shared_ptr<const OptionTable> names_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>("", "");
    t->add(string_list_option("names", "some names").with_default("[a, b]"));
    t->add(string_list_option("colours", "restricted names").one_of({"red", "green", "blue"}).with_default("[]"));
    return t;
  }();
  return table;
}

ConfigSection validate_names(const std::string& yaml) {
  return validate_config(ConfigDocument::parse(yaml, "names.yaml"), names_table());
}

ConfigError names_error_of(const std::string& yaml) {
  try {
    validate_names(yaml);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return ConfigError("", YAML::Mark::null_mark(), "", "");
}

TEST(StringLists, ListAndStringFormsGiveTheSameNames) {
  const std::vector<std::string> expected{"d", "delta_theta", "V_bar"};
  EXPECT_EQ(validate_names("names: [d, delta_theta, V_bar]\n").string_list("names"), expected);
  EXPECT_EQ(validate_names("names: \"d, delta_theta V_bar\"\n").string_list("names"), expected);
  EXPECT_EQ(validate_names("names:\n  - d\n  - delta_theta\n  - V_bar\n").string_list("names"), expected);
  EXPECT_TRUE(validate_names("names: []\n").string_list("names").empty());
  EXPECT_EQ(validate_names("{}\n").string_list("names"), (std::vector<std::string>{"a", "b"}));  // the default
  EXPECT_EQ(validate_names("names: [x]\n").resolved()["names"], nlohmann::ordered_json::array({"x"}));
}

TEST(StringLists, MistakesPointAtTheEntry) {
  ConfigError e = names_error_of("names: [a, b, a]\n");
  EXPECT_EQ(e.key_path(), "names");
  EXPECT_TRUE(contains(e.problem(), "'a' is listed twice")) << e.what();
  EXPECT_EQ(e.column(), 15);  // the second 'a'
  e = names_error_of("names: [a, [b]]\n");
  EXPECT_EQ(e.key_path(), "names[1]");
  EXPECT_TRUE(contains(e.problem(), "expected a name, got a list")) << e.what();
  e = names_error_of("names: [a, \"b c\"]\n");
  EXPECT_TRUE(contains(e.problem(), "one name per entry")) << e.what();
  e = names_error_of("names: {a: 1}\n");
  EXPECT_TRUE(contains(e.problem(), "expected a list of names, like [d, V_bar] (or [] for none), got a map")) << e.what();
  e = names_error_of("names:\n");
  EXPECT_TRUE(contains(e.problem(), "got nothing")) << e.what();
  e = names_error_of("colours: [red, gren]\n");
  EXPECT_TRUE(contains(e.problem(), "'gren' is not one of: red, green, blue; did you mean 'green'?")) << e.what();
  EXPECT_EQ(e.column(), 16);
}

TEST(StringLists, ExplainNamesTheType) {
  EXPECT_TRUE(contains(explain_markdown(*names_table()), "| `names` | list of names | `[a, b]` |"));
}

// --- Model section against the plugin -------------------------------------------------------

TEST(ModelConfig, LoadsModelWithParametersAndDefaults) {
  const ConfigSection root =
      validate_text("model:\n  plugin: duffing\n  parameters: {omega: 1.5, b: 0.2}\noutput: out\n");
  const LoadedModel loaded = load_model(root.section("model"), std::nullopt, build_tree_loader());
  const Model& m = *loaded.model;
  EXPECT_EQ(m.name(), "duffing");
  EXPECT_EQ(loaded.parameters[m.parameter_index("omega")], 1.5);
  EXPECT_EQ(loaded.parameters[m.parameter_index("b")], 0.2);
  EXPECT_EQ(loaded.parameters[m.parameter_index("c")], m.default_parameters()[m.parameter_index("c")]);
  const auto described = loaded.describe();
  EXPECT_EQ(described["plugin"], "duffing");
  EXPECT_EQ(described["abi_version"], SWIMCONT_MODEL_ABI_VERSION);
  EXPECT_EQ(described["parameters"]["omega"], 1.5);
}

TEST(ModelConfig, OptionsAndParametersMayBeWrittenAsReals) {
  // links: 3.0 and 2e0 pass validation as integers; the model must read them so too.
  const ConfigSection root = validate_text("model:\n  plugin: duffing\n  parameters: {omega: 2e0, A: 1.6e1}\noutput: out\n");
  const LoadedModel m = load_model(root.section("model"), std::nullopt, build_tree_loader());
  EXPECT_EQ(m.parameters[m.model->parameter_index("omega")], 2.0);
  EXPECT_EQ(m.parameters[m.model->parameter_index("A")], 16.0);
  const ConfigSection nlink = validate_text("model:\n  plugin: nlink\n  options: {links: 4.0}\noutput: out\n");
  EXPECT_EQ(load_model(nlink.section("model"), std::nullopt, build_tree_loader()).model->state_dimension(), 3);
  EXPECT_EQ(integer_of(YAML::Load("3.0")), 3);
  EXPECT_EQ(integer_of(YAML::Load("1e3")), 1000);
}

TEST(ModelConfig, UnknownParameterSuggestsTheName) {
  const ConfigError e = model_error_of("model:\n  plugin: duffing\n  parameters: {omgea: 1}\noutput: out\n");
  EXPECT_EQ(e.key_path(), "model.parameters.omgea");
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(contains(e.problem(), "did you mean 'omega'?")) << e.what();
}

TEST(ModelConfig, NonPositiveFrequencyIsRejected) {
  for (const std::string value : {"0", "-1"}) {
    const ConfigError e = model_error_of("model:\n  plugin: duffing\n  parameters:\n    omega: " + value +
                                         "\noutput: out\n");
    EXPECT_EQ(e.key_path(), "model.parameters.omega") << value;
    EXPECT_EQ(e.line(), 4) << value;
    EXPECT_EQ(e.column(), 12) << value;
  }
  const ConfigError inf = model_error_of("model:\n  plugin: duffing\n  parameters: {omega: .inf}\noutput: out\n");
  EXPECT_TRUE(contains(inf.problem(), "finite")) << inf.what();
}

TEST(ModelConfig, OptionsAreCheckedAgainstThePlugin) {
  const ConfigError links = model_error_of("model:\n  plugin: nlink\n  options: {links: 1}\noutput: out\n");
  EXPECT_EQ(links.key_path(), "model.options.links");
  EXPECT_EQ(links.line(), 3);
  EXPECT_TRUE(contains(links.problem(), "outside the admissible range [2,")) << links.what();
  const ConfigError unknown = model_error_of("model:\n  plugin: nlink\n  options: {link: 3}\noutput: out\n");
  EXPECT_TRUE(contains(unknown.problem(), "did you mean 'links'?")) << unknown.what();
  const ConfigError type = model_error_of("model:\n  plugin: nlink\n  options: {links: 2.5}\noutput: out\n");
  EXPECT_TRUE(contains(type.problem(), "expected an integer")) << type.what();
}

TEST(ModelConfig, MissingPluginIsAPluginErrorAtItsKey) {
  try {
    const ConfigSection root = validate_text("model:\n  plugin: nlinc\noutput: out\n");
    load_model(root.section("model"), std::nullopt, build_tree_loader());
    FAIL();
  } catch (const PluginConfigError& e) {
    EXPECT_EQ(e.key_path(), "model.plugin");
    EXPECT_EQ(e.line(), 2);
    EXPECT_TRUE(contains(e.problem(), "not found")) << e.what();
    EXPECT_TRUE(contains(e.problem(), "did you mean 'nlink'?")) << e.what();
  }
}

TEST(ModelConfig, PluginNamesArePlainNames) {
  // A plugin is code: a config cannot point at a library path.
  try {
    const ConfigSection root = validate_text("model:\n  plugin: ../../tmp/evil\noutput: out\n");
    load_model(root.section("model"), std::nullopt, build_tree_loader());
    FAIL();
  } catch (const PluginConfigError& e) {
    FAIL() << "an invalid name is an input error (exit 2), not an unusable plugin (exit 3): " << e.what();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.problem(), "not a path")) << e.what();
    EXPECT_EQ(e.key_path(), "model.plugin");
  }
}

TEST(ModelConfig, PluginFileMustMatchTheNamedPlugin) {
  const std::filesystem::path file = std::filesystem::path(SWIMCONT_BUILD_PLUGIN_DIR) / "swimcont_model_duffing.so";
  ValidationContext context;
  context.provided_elsewhere = {"model.plugin"};
  const ConfigSection anonymous = validate_text("model:\n  parameters: {omega: 2}\noutput: out\n", context);
  const LoadedModel loaded = load_model(anonymous.section("model"), file, build_tree_loader());
  EXPECT_TRUE(loaded.from_plugin_file);
  EXPECT_EQ(loaded.model->name(), "duffing");
  const ConfigSection named = validate_text("model:\n  plugin: nlink\noutput: out\n");
  EXPECT_THROW(load_model(named.section("model"), file, build_tree_loader()), ConfigError);
}

// --- The tables themselves ------------------------------------------------------------------

TEST(OptionTables, DefaultsSatisfyTheirOwnSpecs) {
  for (const auto& command : registered_commands()) EXPECT_NO_THROW(check_table_defaults(*command.config_table()));
}

TEST(OptionTables, KeyPathsAreUniqueAndComplete) {
  const auto paths = accepted_key_paths(*simulate_config_table());
  std::set<std::string> names;
  for (const auto& kp : paths) EXPECT_TRUE(names.insert(kp.path).second) << kp.path;
  for (const char* expected : {"model", "model.plugin", "model.options", "model.parameters", "simulate",
                               "simulate.initial_state", "simulate.periods", "simulate.until_converged",
                               "simulate.tolerance", "simulate.samples_per_period", "simulate.integrator",
                               "simulate.integrator.relative_tolerance", "simulate.integrator.absolute_tolerance",
                               "simulate.integrator.initial_step", "simulate.integrator.max_steps", "output"})
    EXPECT_TRUE(names.count(expected)) << expected;
  EXPECT_EQ(names.size(), 16u);
}

TEST(OptionTables, ExplainListsEveryKey) {
  for (const auto& command : registered_commands()) {
    const auto table = command.config_table();
    const std::string text = explain_text(*table), markdown = explain_markdown(*table);
    for (const auto& kp : accepted_key_paths(*table)) {
      EXPECT_TRUE(contains(text, kp.path)) << kp.path;
      EXPECT_TRUE(contains(markdown, "`" + kp.path + "`")) << kp.path;
      EXPECT_TRUE(contains(text, kp.spec->doc)) << kp.path;
    }
  }
}

// The user guide's YAML reference is the option table: every key a command accepts has its row,
// exactly as `swimcont <command> --explain --format markdown` prints it (type, default, range
// and doc included), so the docs cannot drift from the code.
TEST(OptionTables, UserGuideHasTheReferenceRowOfEveryKey) {
  std::ifstream in(std::string(SWIMCONT_SOURCE_DIR) + "/docs/user-guide.md");
  ASSERT_TRUE(in) << "docs/user-guide.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  for (const auto& command : registered_commands()) {
    std::istringstream rows(explain_markdown(*command.config_table()));
    std::string row;
    while (std::getline(rows, row)) {
      if (!row.starts_with("| `")) continue;  // the header lines
      EXPECT_TRUE(contains(text.str(), row))
          << "docs/user-guide.md lacks or differs in this row of the `swimcont " << command.name
          << "` reference (paste the output of swimcont " << command.name
          << " --explain --format markdown):\n" << row;
    }
  }
}

TEST(OptionTables, DeclaringAKeyTwiceIsAProgrammingError) {
  OptionTable t("t", "");
  t.add(integer_option("a", ""));
  EXPECT_THROW(t.add(real_option("a", "")), std::logic_error);
}

// --- Settings rules: one statement of each numeric bound (core/settings_rules.hpp) ---------------

// Every rule of a settings struct: its default satisfies it, a value just outside each finite end
// (and NaN for a real field) is refused by the struct's validate(), naming the field.
template <class Settings>
void expect_rules_hold(const Settings& defaults) {
  EXPECT_TRUE(defaults.validate().empty()) << defaults.validate().front().field;
  for (const FieldRule<Settings>& rule : Settings::field_rules()) {
    std::vector<double> outside;
    const double step = rule.is_integer() ? 1.0 : 0.0;
    if (rule.range.has_lower()) outside.push_back(rule.range.lower_open ? rule.range.lower : rule.range.lower - (step > 0 ? step : 1e-3));
    if (rule.range.has_upper()) outside.push_back(rule.range.upper_open ? rule.range.upper : rule.range.upper + (step > 0 ? step : 1e-3));
    if (!rule.is_integer()) outside.push_back(std::nan(""));
    ASSERT_FALSE(outside.empty()) << rule.field << " has a rule that bounds nothing";
    for (double v : outside) {
      Settings s = defaults;
      std::visit([&](auto member) { s.*member = static_cast<std::remove_reference_t<decltype(s.*member)>>(v); }, rule.member);
      bool named = false;
      for (const SettingsViolation& violation : s.validate()) named = named || violation.field == rule.field;
      EXPECT_TRUE(named) << rule.field << " = " << v << " was accepted";
    }
  }
}

TEST(SettingsRules, EveryRuleIsCheckedByItsStructsValidate) {
  expect_rules_hold(ContinuationSettings{});
  expect_rules_hold(OrbitSettings{});
  PitchforkCurveSettings follow;
  follow.second_lower = 0.0;  // a range: the defaults leave it to the run
  follow.second_upper = 1.0;
  expect_rules_hold(follow);
  expect_rules_hold(IntegratorOptions{});
  expect_rules_hold(SimulationOptions{});
  expect_rules_hold(GaitOptimisationOptions{});
}

// The keys read their range from the field, so the command line and the library refuse the same
// values: these bounds were once stated only in the tables (newton.max_iterations <= 100,
// transient_periods <= 1e6, relative_tolerance < 1, Ipopt's max_iterations <= 1e5) or
// disagreed (follow.max_points: 2 in the table, 1 in the library).
TEST(SettingsRules, TheOptionTablesAndTheLibraryStateTheSameBounds) {
  auto spec_of = [](const OptionTable& root, const std::string& path) -> const OptionSpec& {
    for (const KeyPath& kp : accepted_key_paths(root))
      if (kp.path == path) return *kp.spec;
    throw std::logic_error("no key " + path);
  };
  const auto cont = continue_config_table();
  EXPECT_EQ(spec_of(*cont, "continue.newton.max_iterations").range_text(), "[1, 100]");
  EXPECT_EQ(spec_of(*cont, "continue.follow.max_points").range_text(), "[2, inf)");
  EXPECT_EQ(spec_of(*cont, "continue.start.transient_periods").range_text(), "[0, 1000000]");
  EXPECT_EQ(spec_of(*cont, "continue.start.integrator.relative_tolerance").range_text(), "(0, 1)");
  EXPECT_EQ(spec_of(*cont, "continue.mesh.ncol").range_text(), "[2, 7]");
  EXPECT_EQ(spec_of(*cont, "continue.step.min").default_text(), "1e-6");

  ContinuationSettings c;
  c.newton_max_iterations = 101;
  ASSERT_EQ(c.validate().size(), 1u);
  EXPECT_EQ(c.validate()[0].field, "newton_max_iterations");
  EXPECT_EQ(c.validate()[0].problem, "must be between 1 and 100, not 101");
  PitchforkCurveSettings f;
  f.second_lower = 0, f.second_upper = 1, f.max_points = 1;
  ASSERT_EQ(f.validate().size(), 1u);
  EXPECT_EQ(f.validate()[0].problem, "must be at least 2, not 1");
  OrbitSettings o;
  o.transient_periods = 2000000;
  o.integrator.relative_tolerance = 1.0;
  ASSERT_EQ(o.validate().size(), 2u);
  EXPECT_EQ(o.validate()[0].field, "transient_periods");
  EXPECT_EQ(o.validate()[1].field, "integrator.relative_tolerance");
  EXPECT_EQ(o.validate()[1].problem, "must be in (0, 1), not 1");
  ContinuationSettings never;
  never.adapt_mesh_every = -1;
  EXPECT_EQ(never.validate()[0].problem, "must not be negative, not -1 (0: never)");
}

TEST(SettingsRules, AKeyOfTheWrongTypeForItsFieldIsAProgrammingError) {
  EXPECT_THROW(real_option("ntst", "").of_field(OrbitSettings{}, "ntst"), std::logic_error);
  EXPECT_THROW(integer_option("ntst", "").of_field(OrbitSettings{}, "no_such_field"), std::logic_error);
  EXPECT_EQ(integer_option("ntst", "").of_field(OrbitSettings{}, "ntst").default_text(), "50");
}

TEST(SettingsRules, RangesSayWhatTheyRequire) {
  EXPECT_EQ(greater_than(0).requirement(), "must be positive");
  EXPECT_EQ(at_least(0).requirement(), "must not be negative");
  EXPECT_EQ(at_least(2).requirement(), "must be at least 2");
  EXPECT_EQ(greater_than(0).below(1).requirement(), "must be in (0, 1)");
  EXPECT_FALSE(greater_than(0).contains(0.0));
  EXPECT_TRUE(at_least(0).contains(0.0));
  EXPECT_FALSE(at_least(0).contains(std::nan("")));
  EXPECT_FALSE(between(2, 7).contains(7.5));
  EXPECT_TRUE(between(2, 7).contains(7));
}

TEST(Helpers, EditDistanceCountsTranspositionsOnce) {
  EXPECT_EQ(edit_distance("periods", "periods"), 0u);
  EXPECT_EQ(edit_distance("period", "periods"), 1u);
  EXPECT_EQ(edit_distance("omgea", "omega"), 1u);
  EXPECT_EQ(edit_distance("Omega", "omega"), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(closest_match("tolerence", {"periods", "tolerance"}), "tolerance");
  EXPECT_EQ(closest_match("zzz", {"periods", "tolerance"}), "");
}

TEST(Helpers, YamlToJsonKeepsTypesAndOrder) {
  const auto j = yaml_to_json(YAML::Load("b: 1\na: 2.5\nc: true\nd: \"7\"\ne: [1, x]\n"));
  EXPECT_EQ(j.begin().key(), "b");
  EXPECT_TRUE(j["b"].is_number_integer());
  EXPECT_TRUE(j["a"].is_number_float());
  EXPECT_TRUE(j["c"].is_boolean());
  EXPECT_TRUE(j["d"].is_string());
  EXPECT_EQ(j["e"][1], "x");
}

}  // namespace
}  // namespace swimcont::app
