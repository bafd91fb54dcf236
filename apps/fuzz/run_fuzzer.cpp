// libFuzzer target for whole runs (docs/reliability.md): the first byte picks the command
// (simulate, continue, optimise), the rest is its YAML file, which is run through the real
// command line (swimcont_main) into a scratch folder. Any outcome the user guide lists is fine
// (exit 0, 1, 2, 3 or 128 + signal, with the manifest saying how the run ended); a crash, a
// sanitizer report, an exception escaping swimcont_main, an undocumented exit status or a
// manifest left "running" is a finding. The cost keys are clamped before the run (a fuzzed
// `periods: 1e9` is valid input, but not a bug), so that each input runs in well under a second.
// Built with -DSWIMCONT_FUZZ=ON (apps/CMakeLists.txt); scripts/test.sh runs it on apps/fuzz/run_corpus.
#include "apps/command.hpp"
#include "apps/folder_lock.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path& scratch() {
  static const fs::path folder = [] {
    char name[] = "/tmp/swimcont-run-fuzz-XXXXXX";
    const char* made = ::mkdtemp(name);
    if (!made) std::abort();
    ::setenv("SWIMCONT_PLUGIN_PATH", SWIMCONT_FUZZ_PLUGIN_DIR, 1);
    return fs::path(made);
  }();
  return folder;
}

// Sets section[key] to at most `largest` where it is a number above it.
void clamp(YAML::Node section, const char* key, double largest) {
  if (!section.IsMap()) return;
  YAML::Node value = section[key];
  if (!value.IsScalar()) return;
  double v = 0.0;
  if (YAML::convert<double>::decode(value, v) && !(v <= largest)) section[key] = largest;
}

std::string bounded_text(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return text;  // not YAML (or more than one document): the command must say so
  }
  if (!root.IsMap()) return text;
  for (const char* command : {"simulate", "continue", "optimise"}) {
    YAML::Node section = root[command];
    if (!section.IsMap()) continue;
    clamp(section, "periods", 3);
    clamp(section, "samples_per_period", 20);
    clamp(section, "max_points", 12);
    clamp(section, "max_iterations", 5);
    for (const char* sub : {"start", "mesh", "follow", "step", "integrator"}) {
      YAML::Node s = section[sub];
      if (!s.IsMap()) continue;
      clamp(s, "transient_periods", 5);
      clamp(s, "ntst", 24);
      clamp(s, "max_ntst", 48);
      clamp(s, "max_points", 8);
      clamp(s, "max_steps", 100000);
    }
  }
  YAML::Emitter out;
  out << root;
  return out.good() ? std::string(out.c_str()) : text;
}

bool documented_status(int status) {
  return status == 0 || status == 1 || status == 2 || status == 3 || status == 130 || status == 143 || status == 129;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const commands[] = {"simulate", "continue", "optimise"};
  const char* command = commands[data[0] % 3];
  const fs::path config = scratch() / "config.yaml", output = scratch() / "out";
  std::error_code ec;
  fs::remove_all(output, ec);
  {
    std::ofstream file(config, std::ios::binary | std::ios::trunc);
    file << bounded_text(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  }
  const std::string config_arg = config.string(), output_arg = output.string();
  const std::vector<const char*> argv = {"swimcont", command, config_arg.c_str(), "--output", output_arg.c_str(),
                                         "--quiet"};
  int status = 0;
  try {
    status = swimcont::app::swimcont_main(static_cast<int>(argv.size()), argv.data());
  } catch (...) {
    std::abort();  // swimcont_main turns every failure into a message and an exit status
  }
  if (!documented_status(status)) std::abort();
  // A run that created its folder ends with a manifest that says how it ended, and its lock gone.
  if (fs::exists(output / "manifest.json")) {
    std::ifstream in(output / "manifest.json");
    const auto manifest = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (manifest.is_discarded() || manifest.value("status", "") == "running") std::abort();
    if ((status == 0) != (manifest.value("status", "") == "completed")) std::abort();
  }
  if (fs::exists(output / swimcont::app::kLockFileName)) std::abort();
  return 0;
}
