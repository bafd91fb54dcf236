// Plugins whose instance description (swimcont_model_info, include/swimcont/model_abi.h) has one
// defect each: the linear oscillator of oscillator.hpp through the SDK, with the table's info()
// replaced by a copy that a patch function breaks. swimcont must refuse each at load with a
// PluginError naming the plugin and the field (validate_model_info, core/plugin_loader.hpp).
#pragma once

#include "oscillator.hpp"

#include <vector>

namespace broken {

using InfoPatch = void (*)(swimcont_model_info& info, std::vector<swimcont_parameter_info>& parameters);

template <class M, InfoPatch patch>
struct DefectiveInfoTable {
  using Base = ::swimcont::sdk::detail::Table<M>;
  static const swimcont_model_info* info(const swimcont_model_instance* instance) {
    static thread_local swimcont_model_info copy;
    static thread_local std::vector<swimcont_parameter_info> parameters;
    copy = *Base::info(instance);
    parameters.assign(copy.parameters, copy.parameters + copy.parameter_count);
    copy.parameters = parameters.data();
    patch(copy, parameters);
    return &copy;
  }
  static const swimcont_model_table* table() {
    static const swimcont_model_table t = [] {
      swimcont_model_table tab = *Base::table();
      tab.info = &info;
      return tab;
    }();
    return &t;
  }
};

}  // namespace broken

// Exports the two entry points for model M with its description broken by PATCH.
#define SWIMCONT_EXPORT_DEFECTIVE_MODEL(M, PATCH)                                                        \
  extern "C" __attribute__((visibility("default"))) uint32_t swimcont_model_abi_version(void) {         \
    return SWIMCONT_MODEL_ABI_VERSION;                                                                   \
  }                                                                                                      \
  extern "C" __attribute__((visibility("default"))) const swimcont_model_table* swimcont_model_get_table( \
      void) {                                                                                            \
    return ::broken::DefectiveInfoTable<M, PATCH>::table();                                              \
  }
