// A test plugin: the Duffing oscillator (models/duffing/duffing.hpp) whose evaluations with
// A > gate_above wait until the file named by SWIMCONT_TEST_GATE exists (no waiting when the
// variable is unset); while the first waits, the file GATE.waiting exists. A test holds a run
// inside a chosen cell this way, signals it there and then opens the gate: an interrupt lands in
// a known cell however fast the cells are (tests/sweep_cli_test.cpp). A gate not opened within
// 120 s fails the evaluation.
#include "../duffing/duffing.hpp"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <stdexcept>
#include <thread>

namespace {

namespace sdk = swimcont::sdk;

// Blocks until the gate file exists; once it has, never again (one file-system check per call
// until then).
void pass_gate() {
  static std::atomic<bool> open{false};
  if (open.load()) return;
  const char* gate = std::getenv("SWIMCONT_TEST_GATE");
  if (gate) std::ofstream(std::string(gate) + ".waiting").put('\n');
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (gate && !std::filesystem::exists(gate)) {
    if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("the test's gate file was never created");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  open.store(true);
}

struct GatedDuffing : swimcont_models::Duffing {
  static constexpr const char* name = "gated_duffing";
  static constexpr const char* description = "Duffing oscillator whose evaluations wait for a file (for tests)";

  explicit GatedDuffing(sdk::Declaration& d)
      : Duffing(d),
        gate_above(d.parameter({.name = "gate_above", .default_value = sdk::kInfinity,
                                .doc = "evaluations with A above this wait for the file SWIMCONT_TEST_GATE"})) {}

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    if (p[A] > p[gate_above]) pass_gate();
    Duffing::rhs(t, z, p, f);
  }

  sdk::ParameterId gate_above;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(GatedDuffing)
