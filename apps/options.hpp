// Option tables: the single source of truth for every key of a command's YAML file.
//
// Each command section (model, simulate, and later continue, ...) is an OptionTable that
// declares each key once: name, type, default, whether it is required, its admissible range
// or values, and a one-line doc. The same table drives
//   - the defaults            (ConfigSection::integer("periods") returns the default when absent),
//   - the validation          (validate_config: unknown key with "did you mean", wrong type,
//                              out-of-range value, missing required key, duplicate key; one
//                              ConfigError "FILE:LINE:COLUMN: key 'simulate.periods': <problem>"),
//   - `swimcont <command> --explain`   (explain_text / explain_markdown),
//   - the docs' YAML reference (accepted_key_paths lists every key path; a test compares
//                              docs/user-guide.md with it),
// so they cannot disagree (COCO and BifurcationKit do the same).
//
// How to add a command's table (for example `continue`):
//   1. Write a function returning its section table, next to the command:
//        std::shared_ptr<const OptionTable> continuation_section_table() {
//          auto t = std::make_shared<OptionTable>("continue", "pseudo-arclength continuation ...");
//          t->add(string_option("parameter", "the free parameter").is_required());
//          t->add(real_option("step", "initial arclength step").with_default("0.01").greater_than(0));
//          t->add(table_option("integrator", integrator_table()));  // nested tables are shared
//          return t;
//        }
//   2. Its root table is the model section plus its own section plus the output folder:
//        root_config_table("continue", "...", continuation_section_table())   (apps/model_config.hpp)
//   3. Register the command (apps/command.hpp, registered_commands() in apps/command.cpp) with
//      that root table; the command line, --explain and validation then come for free.
//   4. In the run function, read values through ConfigSection (section("continue").real("step")),
//      and report checks that need the model (a parameter name, a list length) with
//      ConfigSection::fail(key, problem), so that they too name file, line and key.
//   5. Document the new keys in docs/user-guide.md (the docs test lists the ones missing).
#pragma once

#include "core/did_you_mean.hpp"  // did_you_mean, closest_match: one helper for every message

#include "core/errors.hpp"
#include "core/settings_rules.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace swimcont::app {

// The largest configuration file read (bytes): far above any real one, far below what would
// exhaust memory in the YAML parser.
inline constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;
// The most values (scalars, lists, maps) a configuration may hold once its aliases are expanded.
inline constexpr long kMaxConfigValues = 1000000;

enum class OptionType { boolean, integer, real, string, real_list, string_list, map, table };

class OptionTable;

// One key of a section.
struct OptionSpec {
  std::string name;
  OptionType type = OptionType::string;
  OptionType element_type = OptionType::real;  // value type of a map: integer or real
  std::string doc;
  bool required = false;
  std::optional<std::string> default_yaml;  // the default as YAML text ("200", "1e-9", "true", "{}")
  std::string default_doc;                  // default computed at run time, in words ("zeros")
  std::optional<double> lower, upper;       // numeric range (of each element for lists and maps)
  bool lower_open = false, upper_open = false;
  std::vector<std::string> allowed;         // admissible strings (of each element for string lists), if restricted
  std::shared_ptr<const OptionTable> table;  // nested table (type == table)

  OptionSpec& with_default(std::string yaml);
  // A default taken from a settings struct (its single source), written as YAML ("1e-6", "0.3").
  OptionSpec& with_default(double value);
  OptionSpec& with_default(int value);
  OptionSpec& default_described(std::string words);
  OptionSpec& is_required();
  OptionSpec& at_least(double value);
  OptionSpec& greater_than(double value);
  OptionSpec& at_most(double value);
  OptionSpec& less_than(double value);
  OptionSpec& one_of(std::vector<std::string> values);
  OptionSpec& within(const FieldRange& range);
  // A key that sets one numeric field of a settings struct: its default and its range are the
  // struct's (`defaults`' value, Settings::field_rules(): core/settings_rules.hpp), stated there
  // only. A key and its field disagreeing on integer or real is a programming error.
  template <class Settings>
  OptionSpec& of_field(const Settings& defaults, std::string_view field);

  std::string type_name() const;    // "integer", "list of numbers", "map of name: integer", ...
  std::string range_text() const;   // "[1, 1e+08]", "(0, inf)", "one of: a, b", or ""
  std::string default_text() const; // the default for humans: "200", "zeros", "required", ""
};

template <class Settings>
OptionSpec& OptionSpec::of_field(const Settings& defaults, std::string_view field) {
  const FieldRule<Settings>& rule = rule_of<Settings>(field);
  if (rule.is_integer() != (type == OptionType::integer))
    throw std::logic_error("option '" + name + "' and its field '" + std::string(field) + "' differ in type");
  const double value = rule.value_in(defaults);
  if (rule.is_integer())
    with_default(std::to_string(static_cast<long long>(value)));
  else
    with_default(value);
  return within(rule.range);
}

OptionSpec boolean_option(std::string name, std::string doc);
OptionSpec integer_option(std::string name, std::string doc);
OptionSpec real_option(std::string name, std::string doc);
OptionSpec string_option(std::string name, std::string doc);
OptionSpec real_list_option(std::string name, std::string doc);
// A list of names: a YAML list [d, delta_theta], or one string "d, delta_theta" (commas or
// spaces between names); [] is the empty list. Each name is a plain word; no name twice.
OptionSpec string_list_option(std::string name, std::string doc);
// A map of free names (checked later, e.g. against a plugin) to values of value_type: integer,
// real, or real_list (a list of numbers each, like {omega: [0.5, 20]}).
OptionSpec map_option(std::string name, OptionType value_type, std::string doc);
OptionSpec table_option(std::string name, std::shared_ptr<const OptionTable> table);

// A section: an ordered list of keys.
class OptionTable {
 public:
  OptionTable(std::string name, std::string doc);
  // Adds a key; a second key with the same name is a programming error (std::logic_error).
  OptionTable& add(OptionSpec spec);
  const std::string& name() const { return name_; }
  const std::string& doc() const { return doc_; }
  const std::vector<OptionSpec>& options() const { return options_; }
  const OptionSpec* find(std::string_view key) const;
  std::vector<std::string> names() const;

 private:
  std::string name_, doc_;
  std::vector<OptionSpec> options_;
};

// Every accepted key path of a root table, depth first in declaration order: "model",
// "model.plugin", ..., "simulate.integrator.relative_tolerance", "output". Entries of maps
// are free names and are not listed (their key is: "model.parameters").
struct KeyPath {
  std::string path;
  const OptionSpec* spec = nullptr;
};
std::vector<KeyPath> accepted_key_paths(const OptionTable& root);

// Checks that every default of a table parses and satisfies its own spec (std::logic_error).
void check_table_defaults(const OptionTable& table);

// --- Configuration files ----------------------------------------------------------------

// A configuration mistake with its place: "FILE:LINE:COLUMN: key 'simulate.periods': problem".
class ConfigError : public Error {
 public:
  ConfigError(std::string file, YAML::Mark mark, std::string key_path, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 1-based, 0 when unknown
  int column() const { return column_; }  // 1-based, 0 when unknown
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_ = 0, column_ = 0;
  std::string key_path_, problem_;
};

// A YAML file as read.
struct ConfigDocument {
  std::string file;  // as given, for messages
  std::string text;
  YAML::Node root;
  // Reads and parses a file; ConfigError when it cannot be read or is not valid YAML.
  static std::shared_ptr<const ConfigDocument> load(const std::filesystem::path& file);
  static std::shared_ptr<const ConfigDocument> parse(std::string text, std::string file_for_messages);
};

// What the command line provides instead of the file, and hints for keys of other commands.
struct ValidationContext {
  std::set<std::string> provided_elsewhere;        // required key paths satisfied (e.g. "output" by --output)
  std::map<std::string, std::string> foreign_keys;  // top-level key -> why it is not accepted here
};

// A validated section of a document: typed access with the table's defaults, and errors
// that point at the key's place in the file.
class ConfigSection {
 public:
  ConfigSection(std::shared_ptr<const ConfigDocument> document, std::shared_ptr<const OptionTable> table,
                YAML::Node node, std::string path, YAML::Mark mark);

  const ConfigDocument& document() const { return *document_; }
  const OptionTable& table() const { return *table_; }
  const std::string& path() const { return path_; }   // "" for the root, "simulate", ...
  std::string key_path(std::string_view key) const;   // "simulate.periods"
  YAML::Mark mark() const { return mark_; }

  bool given(std::string_view key) const;  // present in the file (with a value)
  bool boolean(std::string_view key) const;
  int64_t integer(std::string_view key) const;
  double real(std::string_view key) const;
  std::string string(std::string_view key) const;
  std::vector<double> real_list(std::string_view key) const;
  std::vector<std::string> string_list(std::string_view key) const;
  struct MapEntry {
    std::string key;
    YAML::Node value;
    YAML::Mark key_mark;
  };
  std::vector<MapEntry> map_entries(std::string_view key) const;  // empty when absent
  ConfigSection section(std::string_view key) const;              // a nested table, defaults when absent

  // Where a key is: its value, its key when the value is empty, or this section when absent.
  YAML::Mark mark_of(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;
  [[noreturn]] void fail_at(YAML::Mark mark, const std::string& key_path, const std::string& problem) const;
  // A valid value the run could not work with (a start orbit that does not converge from this
  // transient, a step budget this model exhausts): the same FILE:LINE:COLUMN: key message, but a
  // run failure (Error, exit 1), not an input error.
  [[noreturn]] void fail_run(std::string_view key, const std::string& problem) const;

  // The section with every default filled in (for the run's manifest).
  nlohmann::ordered_json resolved() const;

 private:
  const OptionSpec& spec(std::string_view key) const;  // std::logic_error for an undeclared key
  YAML::Node value_or_default(std::string_view key) const;

  std::shared_ptr<const ConfigDocument> document_;
  std::shared_ptr<const OptionTable> table_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
};

// The value of a validated scalar by the table's rules: an integer may be written as an
// integral real (3.0, 1e3), which yaml-cpp's as<int64_t>() refuses. For map entries
// (ConfigSection::map_entries); std::logic_error for a value validation would have refused.
int64_t integer_of(const YAML::Node& value);
double real_of(const YAML::Node& value);

// Validates a whole document against a root table; throws the first ConfigError, in file order.
ConfigSection validate_config(std::shared_ptr<const ConfigDocument> document, std::shared_ptr<const OptionTable> root,
                              const ValidationContext& context = {});

// The YAML document as plain JSON (scalars typed as YAML reads them), for the manifest.
nlohmann::ordered_json yaml_to_json(const YAML::Node& node);

// --explain: the table as aligned text, or as a Markdown table (the docs' reference).
std::string explain_text(const OptionTable& root);
std::string explain_markdown(const OptionTable& root);

}  // namespace swimcont::app
