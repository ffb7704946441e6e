#include "dockbench/workflow/option_table.h"

#include <sstream>

namespace dockbench::workflow {

std::string OptionValueText(const OptionValue& value) {
  std::ostringstream text;
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          text << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::vector<int>> ||
                             std::is_same_v<T, std::vector<double>>) {
          for (std::size_t i = 0; i < v.size(); ++i) text << (i ? "," : "") << v[i];
        } else {
          text << v;
        }
      },
      value);
  return text.str();
}

}  // namespace dockbench::workflow
