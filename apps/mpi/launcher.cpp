// swimcont_mpi: the launcher of the MPI sweep (docs/user-guide.md, "MPI"). It links no MPI
// library and none of swimcont's: it finds the MPI module (swimcont_mpi_sweep.so,
// apps/mpi/mpi_sweep.cpp) beside itself (the build tree) or in the install's library folder
// (<prefix>/lib/swimcont, relative to <prefix>/bin), opens it and hands it the command line. So
// where the Open MPI runtime (or the module) is missing, the user gets one message naming the
// missing file and the way out, exit status 3 (the installation is wrong, not the input:
// apps/exit_status.hpp), and nothing is run or written; rather than the dynamic loader's "error
// while loading shared libraries" before any code runs.
#include "apps/child_process.hpp"
#include "apps/exit_status.hpp"
#include "apps/mpi/mpi_module.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Where the module may be, in order: beside this binary (the build tree), then the install's
// folder relative to it (SWIMCONT_MPI_MODULE_RELATIVE_DIR, from the install's bin folder).
// Relative to the binary only, never a folder fixed at build time, so a copied or relocated
// install finds its own module and no other.
std::vector<fs::path> module_candidates(const fs::path& executable) {
  if (executable.empty()) return {};
  const fs::path dir = executable.parent_path();
  return {dir / SWIMCONT_MPI_MODULE_FILE,
          (dir / SWIMCONT_MPI_MODULE_RELATIVE_DIR / SWIMCONT_MPI_MODULE_FILE).lexically_normal()};
}

const char* const kThreadedWayOut = "or run the sweep on one machine's cores with `swimcont sweep CONFIG --jobs N`";

int module_missing(const std::vector<fs::path>& looked) {
  std::string where = "looked for ";
  for (const auto& p : looked) where.append(&p == &looked.front() ? "" : ", ").append(p.string());
  if (looked.empty()) where = "looked nowhere: this program's location is unknown, /proc/self/exe cannot be read";
  std::fprintf(stderr,
               "error: swimcont_mpi: its MPI module %s is missing (%s); nothing was run. Reinstall "
               "swimcont (cmake --install puts the module in the second folder), %s\n",
               SWIMCONT_MPI_MODULE_FILE, where.c_str(), kThreadedWayOut);
  return swimcont::app::kExitPluginError;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<fs::path> candidates = module_candidates(swimcont::app::this_executable());
  const fs::path* module = nullptr;
  for (const auto& candidate : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) {
      module = &candidate;
      break;
    }
  }
  if (!module) return module_missing(candidates);
  // RTLD_NOW: every library the module needs (Open MPI's first) is resolved here, where its
  // absence can be reported, not at a first call halfway through a sweep.
  void* handle = ::dlopen(module->c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    std::fprintf(stderr,
                 "error: swimcont_mpi cannot load its MPI module %s: %s; nothing was run. A library it needs is "
                 "missing or does not fit: for MPI's (libmpi*, libopen-*) install the MPI runtime swimcont was "
                 "built with (Debian's Open MPI: apt-get install openmpi-bin, which brings libopenmpi3), %s\n",
                 module->c_str(), ::dlerror(), kThreadedWayOut);
    return swimcont::app::kExitPluginError;
  }
  const auto entry = reinterpret_cast<swimcont::app::MpiEntryPoint>(::dlsym(handle, swimcont::app::kMpiEntryPointName));
  if (!entry) {
    std::fprintf(stderr, "error: swimcont_mpi: %s is not swimcont's MPI module (it has no %s); nothing was run. "
                         "Reinstall swimcont, %s\n",
                 module->c_str(), swimcont::app::kMpiEntryPointName, kThreadedWayOut);
    return swimcont::app::kExitPluginError;
  }
  return entry(argc, argv);
}
