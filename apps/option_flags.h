// A job's option table (workflow/option_table.h) as CLI11 flags: each entry
// becomes one flag with its help and default, which sets the options
// through the table's own setter (python/option_keywords.h does the same
// for keywords), so neither front-end maps an option by hand.
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "dockbench/workflow/option_table.h"

namespace dockbench {

// keep: which flags to add (a command that runs part of a job, or has its
// own option of a name); empty: all.
template <class Options>
void AddOptionFlags(CLI::App* cmd, const workflow::OptionTable<Options>& table,
                    std::shared_ptr<Options> options,
                    const std::function<bool(const std::string& flag)>& keep = {}) {
  using workflow::OptionKind;
  using workflow::OptionValue;
  const Options defaults{};
  for (const auto& entry : table) {
    if (keep && !keep(entry.flag)) continue;
    const auto* e = &entry;  // the table outlives the command
    auto apply = [e, options](const OptionValue& value) {
      std::string error;
      if (!workflow::ApplyOption(*e, value, false, options.get(), &error))
        throw InputError(error);
    };
    CLI::Option* flag = nullptr;
    switch (e->kind) {
      case OptionKind::kSwitch:
        cmd->add_flag_callback(
            e->flag, [apply, e] { apply(e->switch_sets); }, e->help);
        continue;
      case OptionKind::kInt:
        flag = cmd->add_option_function<int>(
            e->flag, [apply](const int& v) { apply(v); }, e->help);
        break;
      case OptionKind::kReal:
        flag = cmd->add_option_function<double>(
            e->flag, [apply](const double& v) { apply(v); }, e->help);
        break;
      case OptionKind::kText:
      case OptionKind::kChoice:
        flag = cmd->add_option_function<std::string>(
            e->flag, [apply](const std::string& v) { apply(v); }, e->help);
        break;
      case OptionKind::kSeed:
        flag = cmd->add_option_function<std::uint64_t>(
                      e->flag, [apply](const std::uint64_t& v) { apply(v); }, e->help)
                   ->check(SeedText());
        break;
      case OptionKind::kInts:
        flag = cmd->add_option_function<std::vector<int>>(
                      e->flag, [apply](const std::vector<int>& v) { apply(v); }, e->help)
                   ->delimiter(',');
        break;
      case OptionKind::kReals:
        flag =
            cmd->add_option_function<std::vector<double>>(
                   e->flag, [apply](const std::vector<double>& v) { apply(v); }, e->help)
                ->delimiter(',');
        break;
    }
    if (e->count > 0) flag->expected(e->count);
    const std::string shown = workflow::OptionValueText(e->get(defaults));
    if (e->has_default && !shown.empty()) flag->default_str(shown);
  }
}

// A keep predicate for AddOptionFlags: these flags only, or all but these.
inline std::function<bool(const std::string&)> OnlyFlags(std::vector<std::string> flags) {
  return [flags](const std::string& f) {
    return std::find(flags.begin(), flags.end(), f) != flags.end();
  };
}
inline std::function<bool(const std::string&)> AllFlagsBut(
    std::vector<std::string> flags) {
  return [flags](const std::string& f) {
    return std::find(flags.begin(), flags.end(), f) == flags.end();
  };
}

}  // namespace dockbench
