#include "apps/options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace swimcont::app {

namespace {

// Numbers in messages and docs: integers without exponent, others in shortest round-trip form.
std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

// A scalar that may be read as a number or a boolean: untagged and unquoted ("?"), or tagged
// as one of YAML's own numeric or boolean types. Quoted ("!") and `!!str` scalars are strings.
bool is_plain_scalar(const YAML::Node& n) {
  if (!n.IsScalar()) return false;
  const std::string& tag = n.Tag();
  return tag == "?" || tag.empty() || tag == "tag:yaml.org,2002:int" || tag == "tag:yaml.org,2002:float" ||
         tag == "tag:yaml.org,2002:bool";
}

std::optional<double> parse_real(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  double v = 0.0;
  if (!YAML::convert<double>::decode(n, v)) return std::nullopt;
  return v;
}

// Integers; an integral number written as a real (1e4, 200.0) is accepted too.
std::optional<int64_t> parse_integer(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  long long v = 0;
  if (YAML::convert<long long>::decode(n, v)) return static_cast<int64_t>(v);
  const auto r = parse_real(n);
  if (r && std::isfinite(*r) && *r == std::floor(*r) && std::abs(*r) < 9.2e18) return static_cast<int64_t>(*r);
  return std::nullopt;
}

std::optional<bool> parse_boolean(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  bool v = false;
  if (!YAML::convert<bool>::decode(n, v)) return std::nullopt;
  return v;
}

bool is_empty(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }

// The names of a string list: the entries of a YAML list, or the words of one string separated
// by commas or white space ("d, delta_theta"). Each with the place it was read from.
struct NameAt {
  std::string name;
  YAML::Mark mark;
};
std::vector<NameAt> list_names(const YAML::Node& n) {
  std::vector<NameAt> out;
  auto split = [&](const std::string& text, YAML::Mark mark) {
    std::string current;
    for (char c : text + ",") {
      if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
        if (!current.empty()) out.push_back({current, mark});
        current.clear();
      } else {
        current += c;
      }
    }
  };
  if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      if (n[i].IsScalar()) split(n[i].Scalar(), n[i].Mark());
  } else if (n.IsScalar()) {
    split(n.Scalar(), n.Mark());
  }
  return out;
}

std::string describe_node(const YAML::Node& n) {
  if (is_empty(n)) return "nothing (the key has no value)";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  if (n.IsScalar() && n.Tag() == "!") return "the quoted string \"" + n.Scalar() + "\"";
  if (n.IsScalar() && !is_plain_scalar(n)) return "the string \"" + n.Scalar() + "\" (tagged " + n.Tag() + ")";
  return "'" + n.Scalar() + "'";
}

std::string article_type(OptionType type, OptionType element) {
  switch (type) {
    case OptionType::boolean: return "a boolean (true or false)";
    case OptionType::integer: return "an integer";
    case OptionType::real: return "a number";
    case OptionType::string: return "a string";
    case OptionType::real_list: return "a list of numbers, like [1, 0.5]";
    case OptionType::string_list: return "a list of names, like [d, V_bar] (or [] for none)";
    case OptionType::map:
      if (element == OptionType::real_list) return "a map of name: list of numbers, like {name: [0, 1]}";
      return std::string("a map of name: ") + (element == OptionType::integer ? "integer" : "number") +
             ", like {name: 1}";
    case OptionType::table: return "a section (a map of keys)";
  }
  return "?";
}

// "at least 1", "greater than 0", "between 2 and 7", or "" when unbounded.
std::string bound_words(const OptionSpec& s) {
  const bool lo = s.lower && std::isfinite(*s.lower), hi = s.upper && std::isfinite(*s.upper);
  if (lo && hi && !s.lower_open && !s.upper_open)
    return "between " + format_number(*s.lower) + " and " + format_number(*s.upper);
  std::string out;
  if (lo) out = (s.lower_open ? "greater than " : "at least ") + format_number(*s.lower);
  if (hi) out += (out.empty() ? "" : " and ") + std::string(s.upper_open ? "less than " : "at most ") +
                 format_number(*s.upper);
  return out;
}

bool in_range(const OptionSpec& s, double v) {
  if (s.lower && (s.lower_open ? !(v > *s.lower) : !(v >= *s.lower))) return false;
  if (s.upper && (s.upper_open ? !(v < *s.upper) : !(v <= *s.upper))) return false;
  return true;
}

// (key node, value node) of the first entry named key in a map node.
std::optional<std::pair<YAML::Node, YAML::Node>> find_entry(const YAML::Node& map, std::string_view key) {
  if (!map.IsDefined() || !map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return std::make_pair(it->first, it->second);
  return std::nullopt;
}

YAML::Mark first_line_mark() {
  YAML::Mark m;  // pos 0, line 0, column 0: the file's start
  return m;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

class Validator {
 public:
  Validator(const ConfigDocument& doc, const ValidationContext& ctx) : doc_(doc), ctx_(ctx) {}

  [[noreturn]] void fail(YAML::Mark mark, const std::string& path, const std::string& problem) const {
    throw ConfigError(doc_.file, mark, path, problem);
  }

  void table(const OptionTable& t, const YAML::Node& node, const std::string& path, YAML::Mark mark) const {
    const bool root = path.empty();
    if (!is_empty(node) && !node.IsMap()) {
      if (root) fail(node.Mark(), path, "the file must be a map of sections (" + join(t.names(), ", ") + ")");
      fail(node.Mark(), path, "expected " + article_type(OptionType::table, OptionType::real) + " with keys " +
                                  join(t.names(), ", ") + ", got " + describe_node(node));
    }
    std::map<std::string, int> seen;  // key -> line
    if (!is_empty(node)) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const YAML::Node key = it->first;  // a copy: it-> yields a temporary proxy (yaml-cpp)
        if (!key.IsScalar()) fail(key.Mark(), path, "a key must be a plain name, got " + describe_node(key));
        const std::string name = key.Scalar();
        const std::string key_path = path.empty() ? name : path + "." + name;
        if (auto s = seen.find(name); s != seen.end())
          fail(key.Mark(), key_path, "duplicate key (first given at line " + std::to_string(s->second) + ")");
        seen[name] = key.Mark().line + 1;
        const OptionSpec* spec = t.find(name);
        if (!spec) unknown_key(t, name, key_path, key.Mark(), root);
        value(*spec, it->second, key.Mark(), key_path);
      }
    }
    for (const auto& spec : t.options()) {
      if (seen.count(spec.name)) continue;
      const std::string key_path = path.empty() ? spec.name : path + "." + spec.name;
      if (spec.required && !ctx_.provided_elsewhere.count(key_path)) {
        const std::string where = path.empty() ? "" : " in section '" + path + "'";
        fail(mark, key_path, "required key is missing" + where + " (" + spec.doc + ")");
      }
      // An absent section still has to satisfy its own required keys.
      if (spec.type == OptionType::table) table(*spec.table, YAML::Node(), key_path, mark);
    }
  }

 private:
  [[noreturn]] void unknown_key(const OptionTable& t, const std::string& name, const std::string& key_path,
                                YAML::Mark mark, bool root) const {
    if (root)
      if (auto f = ctx_.foreign_keys.find(name); f != ctx_.foreign_keys.end()) fail(mark, key_path, f->second);
    const std::string parent = key_path.substr(0, key_path.size() - name.size());
    if (const std::string hint = did_you_mean(name, t.names(), "", parent); !hint.empty())
      fail(mark, key_path, "unknown key" + hint);
    fail(mark, key_path,
         "unknown key; the keys " + std::string(root ? "of the file" : "of '" + parent.substr(0, parent.size() - 1) + "'") +
             " are: " + join(t.names(), ", "));
  }

  void number(const OptionSpec& spec, OptionType type, const YAML::Node& v, YAML::Mark key_mark,
              const std::string& path) const {
    const YAML::Mark mark = is_empty(v) ? key_mark : v.Mark();
    double x = 0.0;
    if (type == OptionType::integer) {
      const auto i = parse_integer(v);
      if (!i) fail(mark, path, "expected an integer, got " + describe_node(v));
      x = static_cast<double>(*i);
    } else {
      const auto r = parse_real(v);
      if (!r) fail(mark, path, "expected a number, got " + describe_node(v));
      if (!std::isfinite(*r)) fail(mark, path, "expected a finite number, got " + describe_node(v));
      x = *r;
    }
    if (!in_range(spec, x))
      fail(mark, path, "must be " + bound_words(spec) + ", got " + (v.IsScalar() ? v.Scalar() : format_number(x)));
  }

  void value(const OptionSpec& spec, const YAML::Node& v, YAML::Mark key_mark, const std::string& path) const {
    const YAML::Mark mark = is_empty(v) ? key_mark : v.Mark();
    switch (spec.type) {
      case OptionType::boolean:
        if (!parse_boolean(v)) fail(mark, path, "expected a boolean (true or false), got " + describe_node(v));
        return;
      case OptionType::integer:
      case OptionType::real:
        number(spec, spec.type, v, key_mark, path);
        return;
      case OptionType::string: {
        if (!v.IsScalar()) fail(mark, path, "expected a string, got " + describe_node(v));
        if (!spec.allowed.empty() &&
            std::find(spec.allowed.begin(), spec.allowed.end(), v.Scalar()) == spec.allowed.end()) {
          fail(mark, path, "'" + v.Scalar() + "' is not one of: " + join(spec.allowed, ", ") +
                               did_you_mean(v.Scalar(), spec.allowed));
        }
        return;
      }
      case OptionType::real_list: {
        if (!v.IsSequence()) fail(mark, path, "expected " + article_type(spec.type, spec.element_type) + ", got " +
                                                  describe_node(v));
        for (size_t i = 0; i < v.size(); ++i)
          number(spec, OptionType::real, v[i], v.Mark(), path + "[" + std::to_string(i) + "]");
        return;
      }
      case OptionType::string_list: {
        if (!v.IsSequence() && !(v.IsScalar() && !is_empty(v)))
          fail(mark, path, "expected " + article_type(spec.type, spec.element_type) + ", got " + describe_node(v));
        if (v.IsSequence())
          for (size_t i = 0; i < v.size(); ++i) {
            const std::string entry = path + "[" + std::to_string(i) + "]";
            if (!v[i].IsScalar() || is_empty(v[i]))
              fail(v[i].Mark(), entry, "expected a name, got " + describe_node(v[i]));
            if (list_names(v[i]).size() != 1)
              fail(v[i].Mark(), entry, "expected one name per entry, got '" + v[i].Scalar() + "'");
          }
        std::map<std::string, int> seen;
        for (const auto& [name, at] : list_names(v)) {
          if (auto s = seen.find(name); s != seen.end())
            fail(at, path, "'" + name + "' is listed twice");
          seen[name] = at.line + 1;
          if (!spec.allowed.empty() && std::find(spec.allowed.begin(), spec.allowed.end(), name) == spec.allowed.end()) {
            fail(at, path, "'" + name + "' is not one of: " + join(spec.allowed, ", ") + did_you_mean(name, spec.allowed));
          }
        }
        return;
      }
      case OptionType::map: {
        if (is_empty(v)) return;  // an empty map
        if (!v.IsMap()) fail(mark, path, "expected " + article_type(spec.type, spec.element_type) + ", got " +
                                             describe_node(v));
        std::map<std::string, int> seen;
        for (auto it = v.begin(); it != v.end(); ++it) {
          if (!it->first.IsScalar()) fail(it->first.Mark(), path, "a key must be a plain name");
          const std::string entry = path + "." + it->first.Scalar();
          if (auto s = seen.find(it->first.Scalar()); s != seen.end())
            fail(it->first.Mark(), entry, "duplicate key (first given at line " + std::to_string(s->second) + ")");
          seen[it->first.Scalar()] = it->first.Mark().line + 1;
          if (spec.element_type == OptionType::real_list) {
            const YAML::Node list = it->second;  // a copy: it->second belongs to a temporary proxy
            if (!list.IsSequence())
              fail(is_empty(list) ? it->first.Mark() : list.Mark(), entry,
                   "expected a list of numbers, like [0, 1], got " + describe_node(list));
            for (size_t i = 0; i < list.size(); ++i)
              number(spec, OptionType::real, list[i], list.Mark(), entry + "[" + std::to_string(i) + "]");
          } else {
            number(spec, spec.element_type, it->second, it->first.Mark(), entry);
          }
        }
        return;
      }
      case OptionType::table:
        table(*spec.table, v, path, mark);
        return;
    }
  }

  const ConfigDocument& doc_;
  const ValidationContext& ctx_;
};

}  // namespace

// --- OptionSpec ---------------------------------------------------------------------------

OptionSpec& OptionSpec::with_default(std::string yaml) {
  default_yaml = std::move(yaml);
  return *this;
}
OptionSpec& OptionSpec::with_default(double value) {
  // Shortest round-trip text, with the exponent as people write it: 1e-06 -> 1e-6.
  std::string text = format_number(value);
  const size_t e = text.find('e');
  if (e != std::string::npos) {
    size_t digits = e + 1 + ((text[e + 1] == '-' || text[e + 1] == '+') ? 1 : 0);
    while (digits + 1 < text.size() && text[digits] == '0') text.erase(digits, 1);
    if (text[e + 1] == '+') text.erase(e + 1, 1);
  }
  return with_default(text);
}
OptionSpec& OptionSpec::with_default(int value) { return with_default(std::to_string(value)); }
OptionSpec& OptionSpec::default_described(std::string words) {
  default_doc = std::move(words);
  return *this;
}
OptionSpec& OptionSpec::is_required() {
  required = true;
  if (type == OptionType::map) default_yaml.reset();  // a map's implicit default {} is no default
  return *this;
}
OptionSpec& OptionSpec::at_least(double value) {
  lower = value;
  lower_open = false;
  return *this;
}
OptionSpec& OptionSpec::greater_than(double value) {
  lower = value;
  lower_open = true;
  return *this;
}
OptionSpec& OptionSpec::at_most(double value) {
  upper = value;
  upper_open = false;
  return *this;
}
OptionSpec& OptionSpec::less_than(double value) {
  upper = value;
  upper_open = true;
  return *this;
}
OptionSpec& OptionSpec::within(const FieldRange& range) {
  lower = range.has_lower() ? std::optional<double>(range.lower) : std::nullopt;
  upper = range.has_upper() ? std::optional<double>(range.upper) : std::nullopt;
  lower_open = range.lower_open;
  upper_open = range.upper_open;
  return *this;
}
OptionSpec& OptionSpec::one_of(std::vector<std::string> values) {
  allowed = std::move(values);
  return *this;
}

std::string OptionSpec::type_name() const {
  switch (type) {
    case OptionType::boolean: return "boolean";
    case OptionType::integer: return "integer";
    case OptionType::real: return "number";
    case OptionType::string: return "string";
    case OptionType::real_list: return "list of numbers";
    case OptionType::string_list: return "list of names";
    case OptionType::map:
      if (element_type == OptionType::real_list) return "map of lists of numbers";
      return element_type == OptionType::integer ? "map of integers" : "map of numbers";
    case OptionType::table: return "section";
  }
  return "?";
}

std::string OptionSpec::range_text() const {
  if (!allowed.empty()) return "one of: " + join(allowed, ", ");
  if (!lower && !upper) return "";
  return std::string(lower && lower_open ? "(" : "[") + (lower ? format_number(*lower) : "-inf") + ", " +
         (upper ? format_number(*upper) : "inf") + (upper && !upper_open ? "]" : ")");
}

std::string OptionSpec::default_text() const {
  if (required) return "required";
  if (default_yaml) return *default_yaml;
  return default_doc;
}

OptionSpec make_option(std::string name, OptionType type, std::string doc) {
  OptionSpec s;
  s.name = std::move(name);
  s.type = type;
  s.doc = std::move(doc);
  return s;
}
OptionSpec boolean_option(std::string name, std::string doc) {
  return make_option(std::move(name), OptionType::boolean, std::move(doc));
}
OptionSpec integer_option(std::string name, std::string doc) {
  return make_option(std::move(name), OptionType::integer, std::move(doc));
}
OptionSpec real_option(std::string name, std::string doc) {
  return make_option(std::move(name), OptionType::real, std::move(doc));
}
OptionSpec string_option(std::string name, std::string doc) {
  return make_option(std::move(name), OptionType::string, std::move(doc));
}
OptionSpec real_list_option(std::string name, std::string doc) {
  return make_option(std::move(name), OptionType::real_list, std::move(doc));
}
OptionSpec string_list_option(std::string name, std::string doc) {
  return make_option(std::move(name), OptionType::string_list, std::move(doc));
}
OptionSpec map_option(std::string name, OptionType value_type, std::string doc) {
  if (value_type != OptionType::integer && value_type != OptionType::real && value_type != OptionType::real_list)
    throw std::logic_error("map_option: values must be integers, numbers or lists of numbers");
  OptionSpec s = make_option(std::move(name), OptionType::map, std::move(doc));
  s.element_type = value_type;
  s.default_yaml = "{}";
  return s;
}
OptionSpec table_option(std::string name, std::shared_ptr<const OptionTable> table) {
  OptionSpec s = make_option(std::move(name), OptionType::table, table->doc());
  s.table = std::move(table);
  return s;
}

// --- OptionTable --------------------------------------------------------------------------

OptionTable::OptionTable(std::string name, std::string doc) : name_(std::move(name)), doc_(std::move(doc)) {}

OptionTable& OptionTable::add(OptionSpec spec) {
  if (find(spec.name)) throw std::logic_error("option table '" + name_ + "': key '" + spec.name + "' declared twice");
  if (spec.type == OptionType::table && !spec.table)
    throw std::logic_error("option table '" + name_ + "': section '" + spec.name + "' has no table");
  options_.push_back(std::move(spec));
  return *this;
}

const OptionSpec* OptionTable::find(std::string_view key) const {
  for (const auto& o : options_)
    if (o.name == key) return &o;
  return nullptr;
}

std::vector<std::string> OptionTable::names() const {
  std::vector<std::string> out;
  for (const auto& o : options_) out.push_back(o.name);
  return out;
}

static void collect_paths(const OptionTable& t, const std::string& prefix, std::vector<KeyPath>& out) {
  for (const auto& o : t.options()) {
    const std::string path = prefix.empty() ? o.name : prefix + "." + o.name;
    out.push_back({path, &o});
    if (o.type == OptionType::table) collect_paths(*o.table, path, out);
  }
}

std::vector<KeyPath> accepted_key_paths(const OptionTable& root) {
  std::vector<KeyPath> out;
  collect_paths(root, "", out);
  return out;
}

void check_table_defaults(const OptionTable& table) {
  for (const auto& kp : accepted_key_paths(table)) {
    const OptionSpec& s = *kp.spec;
    if (!s.default_yaml) continue;
    if (s.required) throw std::logic_error("key '" + kp.path + "' is required and has a default");
    auto doc = ConfigDocument::parse(*s.default_yaml, "<default of " + kp.path + ">");
    OptionTable probe("", "");
    OptionSpec copy = s;
    copy.name = "value";
    probe.add(copy);
    try {
      Validator(*doc, {}).table(probe, YAML::Load("value: " + *s.default_yaml), "", YAML::Mark());
    } catch (const ConfigError& e) {
      throw std::logic_error("the default of key '" + kp.path + "' is invalid: " + e.problem());
    }
  }
}

// --- ConfigError, ConfigDocument -------------------------------------------------------------

static std::string config_error_text(const std::string& file, int line, int column, const std::string& key_path,
                                     const std::string& problem) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!key_path.empty()) out += "key '" + key_path + "': ";
  return out + problem;
}

ConfigError::ConfigError(std::string file, YAML::Mark mark, std::string key_path, std::string problem)
    : Error(config_error_text(file, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1,
                              key_path, problem)),
      file_(std::move(file)),
      line_(mark.is_null() ? 0 : mark.line + 1),
      column_(mark.is_null() ? 0 : mark.column + 1),
      key_path_(std::move(key_path)),
      problem_(std::move(problem)) {}

std::shared_ptr<const ConfigDocument> ConfigDocument::load(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw ConfigError(file.string(), YAML::Mark::null_mark(), "",
                      std::filesystem::exists(file, ec) ? "not a regular file" : "no such configuration file");
  // The YAML parser needs about a hundred times a file's size in memory: a file far beyond any
  // configuration (a 25 MB initial_state list) is refused before it is parsed.
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxConfigBytes)
    throw ConfigError(file.string(), YAML::Mark::null_mark(), "",
                      "is " + std::to_string(size) + " bytes, more than the " + std::to_string(kMaxConfigBytes) +
                          " a configuration file may have (put large data, e.g. a start orbit, in a run folder "
                          "and use start: {run, label})");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), YAML::Mark::null_mark(), "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

// Where a second YAML document starts, if the text has one: a document marker at column 0
// ("---" after content or after "...", or content after "...").
static std::optional<YAML::Mark> second_document(const std::string& text) {
  auto is_marker = [](const std::string& line, const char* marker) {
    return line.compare(0, 3, marker) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t');
  };
  bool content = false, ended = false;
  YAML::Mark mark;
  std::istringstream in(text);
  std::string line;
  for (mark.line = 0; std::getline(in, line); ++mark.line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (is_marker(line, "---")) {
      if (content || ended) return mark;
      content = line.find_first_not_of(" \t", 3) != std::string::npos && line[line.find_first_not_of(" \t", 3)] != '#';
      continue;
    }
    if (is_marker(line, "...")) {
      ended = true;
      continue;
    }
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#' || (!content && line[first] == '%')) continue;
    if (ended) return mark;
    content = true;
  }
  return std::nullopt;
}

// Counts the values of a node tree as a reader sees them (aliases expanded), down from budget;
// false as soon as it runs out.
static bool within_value_budget(const YAML::Node& node, long& budget) {
  if (--budget < 0) return false;
  if (node.IsSequence() || node.IsMap())
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (node.IsMap() ? !within_value_budget(it->first, budget) || !within_value_budget(it->second, budget)
                       : !within_value_budget(*it, budget))
        return false;
    }
  return true;
}

// The place of the first byte that is not part of valid UTF-8 (YAML files are Unicode; a
// Latin-1 comment would otherwise reach the manifest as bytes no JSON reader accepts).
static std::optional<YAML::Mark> invalid_utf8(const std::string& text) {
  YAML::Mark mark;
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (valid && length > 1) {  // no overlong forms, surrogates or code points beyond U+10FFFF
      uint32_t code = c & (0xFF >> (length + 1));
      for (size_t k = 1; k < length; ++k) code = (code << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
      static const uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
      valid = code >= smallest[length] && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF);
    }
    if (!valid) return mark;
    if (c == '\n') {
      ++mark.line;
      mark.column = 0;
    } else {
      ++mark.column;
    }
    i += length;
    mark.pos = static_cast<int>(i);
  }
  return std::nullopt;
}

std::shared_ptr<const ConfigDocument> ConfigDocument::parse(std::string text, std::string file_for_messages) {
  auto doc = std::make_shared<ConfigDocument>();
  doc->file = std::move(file_for_messages);
  doc->text = std::move(text);
  if (const auto bad = invalid_utf8(doc->text)) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(doc->text[bad->pos]));
    throw ConfigError(doc->file, *bad, "", std::string("the file is not valid UTF-8 (byte ") + byte +
                                             "): save it as UTF-8");
  }
  if (doc->text.size() > kMaxConfigBytes)
    throw ConfigError(doc->file, YAML::Mark::null_mark(), "",
                      "is " + std::to_string(doc->text.size()) + " bytes, more than the " +
                          std::to_string(kMaxConfigBytes) + " a configuration file may have");
  try {
    doc->root = YAML::Load(doc->text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(doc->file, e.mark, "", "YAML syntax error: " + e.msg);
  }
  // One run per file: a second document would be ignored silently otherwise. (Found by a scan
  // of the document markers, not YAML::LoadAll, which loops forever on some malformed input.)
  if (const auto second = second_document(doc->text))
    throw ConfigError(doc->file, *second, "",
                      "the file holds more than one YAML document (a second starts here); a configuration is "
                      "one document: one run per file");
  // Aliases (*a) repeat what their anchor (&a) holds: nested, a few lines expand to billions of
  // values ("billion laughs"), which the manifest's copy of the config would then write out.
  long budget = kMaxConfigValues;
  if (!within_value_budget(doc->root, budget))
    throw ConfigError(doc->file, YAML::Mark::null_mark(), "",
                      "expands to more than " + std::to_string(kMaxConfigValues) +
                          " values (YAML aliases repeating their anchors): write the values out");
  return doc;
}

// --- ConfigSection --------------------------------------------------------------------------

ConfigSection::ConfigSection(std::shared_ptr<const ConfigDocument> document, std::shared_ptr<const OptionTable> table,
                             YAML::Node node, std::string path, YAML::Mark mark)
    : document_(std::move(document)), table_(std::move(table)), node_(std::move(node)), path_(std::move(path)),
      mark_(mark) {}

std::string ConfigSection::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const OptionSpec& ConfigSection::spec(std::string_view key) const {
  const OptionSpec* s = table_->find(key);
  if (!s) throw std::logic_error("key '" + key_path(key) + "' is not declared in its option table");
  return *s;
}

bool ConfigSection::given(std::string_view key) const {
  spec(key);
  const auto e = find_entry(node_, key);
  return e && !is_empty(e->second);
}

YAML::Node ConfigSection::value_or_default(std::string_view key) const {
  const OptionSpec& s = spec(key);
  if (const auto e = find_entry(node_, key); e && !is_empty(e->second)) return e->second;
  if (s.default_yaml) return YAML::Load(*s.default_yaml);
  throw std::logic_error("key '" + key_path(key) + "' has no value and no default: check given() first");
}

bool ConfigSection::boolean(std::string_view key) const { return parse_boolean(value_or_default(key)).value(); }
int64_t ConfigSection::integer(std::string_view key) const { return parse_integer(value_or_default(key)).value(); }
double ConfigSection::real(std::string_view key) const { return parse_real(value_or_default(key)).value(); }
std::string ConfigSection::string(std::string_view key) const { return value_or_default(key).Scalar(); }

std::vector<double> ConfigSection::real_list(std::string_view key) const {
  const YAML::Node v = value_or_default(key);
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) out.push_back(parse_real(v[i]).value());
  return out;
}

std::vector<std::string> ConfigSection::string_list(std::string_view key) const {
  if (spec(key).type != OptionType::string_list)
    throw std::logic_error("key '" + key_path(key) + "' is not a list of names");
  std::vector<std::string> out;
  for (auto& n : list_names(value_or_default(key))) out.push_back(std::move(n.name));
  return out;
}

std::vector<ConfigSection::MapEntry> ConfigSection::map_entries(std::string_view key) const {
  spec(key);
  std::vector<MapEntry> out;
  const auto e = find_entry(node_, key);
  if (!e || !e->second.IsMap()) return out;
  for (auto it = e->second.begin(); it != e->second.end(); ++it)
    out.push_back({it->first.Scalar(), it->second, it->first.Mark()});
  return out;
}

ConfigSection ConfigSection::section(std::string_view key) const {
  const OptionSpec& s = spec(key);
  if (s.type != OptionType::table) throw std::logic_error("key '" + key_path(key) + "' is not a section");
  const auto e = find_entry(node_, key);
  YAML::Node node = e ? e->second : YAML::Node();
  return ConfigSection(document_, s.table, node, key_path(key), e ? (is_empty(e->second) ? e->first.Mark() : e->second.Mark()) : mark_);
}

YAML::Mark ConfigSection::mark_of(std::string_view key) const {
  const auto e = find_entry(node_, key);
  if (!e) return mark_;
  return is_empty(e->second) ? e->first.Mark() : e->second.Mark();
}

void ConfigSection::fail(std::string_view key, const std::string& problem) const {
  throw ConfigError(document_->file, mark_of(key), key_path(key), problem);
}

void ConfigSection::fail_run(std::string_view key, const std::string& problem) const {
  throw Error(ConfigError(document_->file, mark_of(key), key_path(key), problem).what());
}

void ConfigSection::fail_at(YAML::Mark mark, const std::string& key_path, const std::string& problem) const {
  throw ConfigError(document_->file, mark, key_path, problem);
}

nlohmann::ordered_json ConfigSection::resolved() const {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& s : table_->options()) {
    if (s.type == OptionType::table) {
      out[s.name] = section(s.name).resolved();
      continue;
    }
    if (!given(s.name) && !s.default_yaml) {
      out[s.name] = nullptr;
      continue;
    }
    switch (s.type) {
      case OptionType::boolean: out[s.name] = boolean(s.name); break;
      case OptionType::integer: out[s.name] = integer(s.name); break;
      case OptionType::real: out[s.name] = real(s.name); break;
      case OptionType::string: out[s.name] = string(s.name); break;
      case OptionType::real_list: out[s.name] = real_list(s.name); break;
      case OptionType::string_list: out[s.name] = string_list(s.name); break;
      case OptionType::map: {
        nlohmann::ordered_json m = nlohmann::ordered_json::object();
        for (const auto& e : map_entries(s.name)) {
          if (s.element_type == OptionType::integer) {
            m[e.key] = parse_integer(e.value).value();
          } else if (s.element_type == OptionType::real_list) {
            nlohmann::ordered_json list = nlohmann::ordered_json::array();
            for (const auto& x : e.value) list.push_back(parse_real(x).value());
            m[e.key] = list;
          } else {
            m[e.key] = parse_real(e.value).value();
          }
        }
        out[s.name] = m;
        break;
      }
      case OptionType::table: break;
    }
  }
  return out;
}

int64_t integer_of(const YAML::Node& value) {
  if (const auto i = parse_integer(value)) return *i;
  throw std::logic_error("integer_of: not a validated integer");
}

double real_of(const YAML::Node& value) {
  if (const auto r = parse_real(value)) return *r;
  throw std::logic_error("real_of: not a validated number");
}

ConfigSection validate_config(std::shared_ptr<const ConfigDocument> document, std::shared_ptr<const OptionTable> root,
                              const ValidationContext& context) {
  Validator(*document, context).table(*root, document->root, "", first_line_mark());
  return ConfigSection(document, root, document->root, "", first_line_mark());
}

// --- helpers --------------------------------------------------------------------------------

nlohmann::ordered_json yaml_to_json(const YAML::Node& node) {
  if (is_empty(node)) return nullptr;
  if (node.IsSequence()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (size_t i = 0; i < node.size(); ++i) a.push_back(yaml_to_json(node[i]));
    return a;
  }
  if (node.IsMap()) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (auto it = node.begin(); it != node.end(); ++it)
      o[it->first.IsScalar() ? it->first.Scalar() : "?"] = yaml_to_json(it->second);
    return o;
  }
  if (!is_plain_scalar(node)) return node.Scalar();
  long long i = 0;
  if (YAML::convert<long long>::decode(node, i)) return i;
  if (const auto r = parse_real(node)) return *r;
  if (const auto b = parse_boolean(node)) return *b;
  return node.Scalar();
}

std::string explain_text(const OptionTable& root) {
  const auto paths = accepted_key_paths(root);
  size_t w_key = 3, w_type = 4, w_default = 7, w_range = 5;
  for (const auto& kp : paths) {
    w_key = std::max(w_key, kp.path.size());
    w_type = std::max(w_type, kp.spec->type_name().size());
    if (kp.spec->type != OptionType::table) {
      w_default = std::max(w_default, kp.spec->default_text().size());
      w_range = std::max(w_range, kp.spec->range_text().size());
    }
  }
  auto pad = [](const std::string& s, size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  std::ostringstream out;
  out << pad("KEY", w_key) << "  " << pad("TYPE", w_type) << "  " << pad("DEFAULT", w_default) << "  "
      << pad("RANGE", w_range) << "  DESCRIPTION\n";
  for (const auto& kp : paths) {
    const OptionSpec& s = *kp.spec;
    if (s.type == OptionType::table) {
      out << pad(kp.path, w_key) << "  " << pad(s.type_name(), w_type) << "  "
          << pad(s.required ? "required" : "", w_default) << "  " << pad("", w_range) << "  " << s.doc << "\n";
      continue;
    }
    out << pad(kp.path, w_key) << "  " << pad(s.type_name(), w_type) << "  " << pad(s.default_text(), w_default)
        << "  " << pad(s.range_text(), w_range) << "  " << s.doc << "\n";
  }
  return out.str();
}

std::string explain_markdown(const OptionTable& root) {
  std::ostringstream out;
  out << "| key | type | default | range | description |\n|---|---|---|---|---|\n";
  auto cell = [](std::string s) {
    std::string o;
    for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
  };
  for (const auto& kp : accepted_key_paths(root)) {
    const OptionSpec& s = *kp.spec;
    const std::string def = s.type == OptionType::table ? (s.required ? "required" : "") : s.default_text();
    out << "| `" << kp.path << "` | " << s.type_name() << " | " << (def.empty() ? "" : "`" + cell(def) + "`")
        << " | " << cell(s.range_text()) << " | " << cell(s.doc) << " |\n";
  }
  return out.str();
}

}  // namespace swimcont::app
