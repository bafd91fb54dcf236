// libFuzzer target for the configuration loader: any bytes, as the YAML file
// of every command, must give either a valid configuration or one ConfigError, never a crash,
// a sanitizer report, or another exception. A valid configuration must then be readable
// through every key of its option table with the typed accessors (what a command does), so
// validation and access cannot disagree. Built by -DSWIMCONT_FUZZ=ON with clang
// (apps/CMakeLists.txt); scripts/test.sh runs it for a bounded time on apps/fuzz/corpus.
#include "apps/command.hpp"
#include "apps/options.hpp"
#include "apps/run_output.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {

using namespace swimcont::app;

// Reads every key of a validated section as a command would: the given value or the default.
void read_everything(const ConfigSection& section) {
  for (const auto& spec : section.table().options()) {
    if (spec.type == OptionType::table) {
      read_everything(section.section(spec.name));
      continue;
    }
    if (!section.given(spec.name) && !spec.default_yaml) continue;
    switch (spec.type) {
      case OptionType::boolean: (void)section.boolean(spec.name); break;
      case OptionType::integer: (void)section.integer(spec.name); break;
      case OptionType::real: (void)section.real(spec.name); break;
      case OptionType::string: (void)section.string(spec.name); break;
      case OptionType::real_list: (void)section.real_list(spec.name); break;
      case OptionType::string_list: (void)section.string_list(spec.name); break;
      case OptionType::map:
        for (const auto& entry : section.map_entries(spec.name)) {
          if (spec.element_type == OptionType::real_list)
            for (const auto& x : entry.value) (void)real_of(x);
          else
            (void)(spec.element_type == OptionType::integer ? static_cast<double>(integer_of(entry.value))
                                                            : real_of(entry.value));
        }
        break;
      case OptionType::table: break;
    }
    (void)section.mark_of(spec.name);
  }
  (void)json_text(section.resolved());  // as the manifest is written
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::shared_ptr<const ConfigDocument> document;
  try {
    document = ConfigDocument::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const ConfigError&) {
    return 0;  // not YAML: reported with its place, as it should be
  }
  (void)json_text(yaml_to_json(document->root));
  for (const auto& command : registered_commands()) {
    ValidationContext context;
    for (const auto& other : registered_commands())
      if (other.name != command.name) context.foreign_keys[other.name] = "another command's section";
    try {
      read_everything(validate_config(document, command.config_table(), context));
    } catch (const ConfigError& e) {
      (void)e.what();  // a mistake in the file, with its place: fine
    }
  }
  return 0;
}
