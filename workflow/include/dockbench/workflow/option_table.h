// One table of a job's options, read by both front-ends: the command line
// makes a flag of each entry (apps/option_flags.h) and Python a keyword
// argument (python/option_keywords.h), so an option is added once, here,
// with its help and its check. Each entry sets a field of the job's options
// struct and records that the caller gave it (Options::given), so that the
// job can refuse, by name, an option that would not act in its run.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace dockbench::workflow {

enum class OptionKind {
  kSwitch,  // a flag without a value (Python: a bool keyword)
  kInt,
  kReal,
  kText,
  kChoice,  // one of `choices` (an enum's printed names)
  kInts,    // comma-separated on the command line, a sequence in Python
  kReals,
  kSeed,  // an integer in [0, 2^64 - 1]
};

// A value as a front-end hands it over, of the entry's kind.
using OptionValue = std::variant<bool, int, double, std::string, std::vector<int>,
                                 std::vector<double>, std::uint64_t>;

// Which runs of a job an option acts in (a bit set; a job's own scopes).
using OptionScope = unsigned;

template <class Options>
struct OptionEntry {
  std::string flag;     // "--colour-key"
  std::string keyword;  // "colour_key"
  std::string help;
  OptionKind kind = OptionKind::kReal;
  OptionScope scope = ~0u;
  int count = 0;                     // kInts, kReals: exactly this many values (0: any)
  std::vector<std::string> choices;  // kChoice
  bool switch_sets = true;  // kSwitch: the value the flag sets (--no-refine: false)
  // false: the option overrides what an input file says, so its field's
  // value when not given is no default to show (help, Python's None).
  bool has_default = true;
  // false and *error (without the option's name) when the value cannot be
  // taken: an unknown choice, the wrong number of values.
  std::function<bool(Options&, const OptionValue&, std::string* error)> set;
  std::function<OptionValue(const Options&)> get;
};

template <class Options>
using OptionTable = std::vector<OptionEntry<Options>>;

// Sets the entry's field from `value` and records the entry as given.
// false and *error "<name>: <reason>", name being the flag or the keyword
// as the front-end asks.
template <class Options>
bool ApplyOption(const OptionEntry<Options>& entry, const OptionValue& value,
                 bool name_by_keyword, Options* options, std::string* error) {
  std::string why;
  if (!entry.set(*options, value, &why)) {
    *error = (name_by_keyword ? entry.keyword : entry.flag) + ": " + why;
    return false;
  }
  options->given.insert(entry.flag);
  return true;
}

// An option's name as the front-end says it: its flag, or with by_keyword
// its Python keyword; a flag not in the table is named as given.
template <class Options>
std::string OptionName(const OptionTable<Options>& table, const std::string& flag,
                       bool by_keyword) {
  for (const auto& e : table)
    if (e.flag == flag) return by_keyword ? e.keyword : e.flag;
  return flag;
}

// The names (as OptionName says them, table order, comma-separated) of the
// options in `given` that `select` picks; "" when none: what a refusal lists.
template <class Options, class Select>
std::string GivenOptionNames(const OptionTable<Options>& table,
                             const std::set<std::string>& given, bool by_keyword,
                             Select select) {
  std::string names;
  for (const auto& e : table)
    if (given.count(e.flag) && select(e))
      names += (names.empty() ? "" : ", ") + (by_keyword ? e.keyword : e.flag);
  return names;
}

// The value as the command line would print it ("3.09", "huber", "0,0,20";
// "" for an empty list), for help texts and Python's signatures.
std::string OptionValueText(const OptionValue& value);

// Entry makers. A field of a plain type: its value is stored as given;
// range and consistency checks are the options' Validate.
template <class Options, class T>
OptionEntry<Options> FieldOption(std::string flag, std::string keyword, std::string help,
                                 T Options::*field, OptionScope scope) {
  OptionEntry<Options> e;
  e.flag = std::move(flag);
  e.keyword = std::move(keyword);
  e.help = std::move(help);
  e.scope = scope;
  if constexpr (std::is_same_v<T, bool>) {
    e.kind = OptionKind::kSwitch;
  } else if constexpr (std::is_same_v<T, int>) {
    e.kind = OptionKind::kInt;
  } else if constexpr (std::is_same_v<T, double>) {
    e.kind = OptionKind::kReal;
  } else if constexpr (std::is_same_v<T, std::string>) {
    e.kind = OptionKind::kText;
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    e.kind = OptionKind::kSeed;
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    e.kind = OptionKind::kInts;
  } else {
    static_assert(std::is_same_v<T, std::vector<double>>, "an option of another type");
    e.kind = OptionKind::kReals;
  }
  e.set = [field](Options& o, const OptionValue& v, std::string* why) {
    if (!std::holds_alternative<T>(v)) {
      *why = "a value of another kind";
      return false;
    }
    o.*field = std::get<T>(v);
    return true;
  };
  e.get = [field](const Options& o) { return OptionValue(o.*field); };
  return e;
}

// A switch that sets its field to `sets` (--no-refine sets refine false;
// Python's keyword is the field: refine=False).
template <class Options>
OptionEntry<Options> SwitchOption(std::string flag, std::string keyword, std::string help,
                                  bool Options::*field, bool sets, OptionScope scope) {
  OptionEntry<Options> e =
      FieldOption(std::move(flag), std::move(keyword), std::move(help), field, scope);
  e.switch_sets = sets;
  return e;
}

// An option that replaces the value an input file gives (a study's trials,
// an envelope's seed): the job applies it only when given.
template <class Options, class T>
OptionEntry<Options> OverrideOption(std::string flag, std::string keyword,
                                    std::string help, T Options::*field,
                                    OptionScope scope) {
  OptionEntry<Options> e =
      FieldOption(std::move(flag), std::move(keyword), std::move(help), field, scope);
  e.has_default = false;
  return e;
}

// A list of exactly `count` values.
template <class Options, class T>
OptionEntry<Options> ListOption(std::string flag, std::string keyword, std::string help,
                                std::vector<T> Options::*field, int count,
                                OptionScope scope) {
  OptionEntry<Options> e =
      FieldOption(std::move(flag), std::move(keyword), std::move(help), field, scope);
  e.count = count;
  auto store = e.set;
  e.set = [store, count](Options& o, const OptionValue& v, std::string* why) {
    const auto* list = std::get_if<std::vector<T>>(&v);
    if (list && static_cast<int>(list->size()) != count) {
      *why = "expected " + std::to_string(count) + " values, got " +
             std::to_string(list->size());
      return false;
    }
    return store(o, v, why);
  };
  return e;
}

// An enum field, under the names `name_of` prints for `values`.
template <class Options, class E, class NameOf>
OptionEntry<Options> ChoiceOption(std::string flag, std::string keyword, std::string help,
                                  E Options::*field, std::vector<E> values,
                                  NameOf name_of, OptionScope scope) {
  OptionEntry<Options> e;
  e.flag = std::move(flag);
  e.keyword = std::move(keyword);
  e.help = std::move(help);
  e.kind = OptionKind::kChoice;
  e.scope = scope;
  for (E v : values) e.choices.emplace_back(name_of(v));
  std::string what = e.keyword;  // "colour_key" -> "unknown colour key 'x'"
  for (char& c : what)
    if (c == '_') c = ' ';
  e.set = [field, values, name_of, what](Options& o, const OptionValue& v,
                                         std::string* why) {
    const auto* name = std::get_if<std::string>(&v);
    for (E value : values)
      if (name && *name == name_of(value)) {
        o.*field = value;
        return true;
      }
    std::string list;
    for (E value : values)
      list += (list.empty() ? "" : ", ") + std::string(name_of(value));
    *why =
        "unknown " + what + " '" + (name ? *name : std::string("?")) + "' (" + list + ")";
    return false;
  };
  e.get = [field, name_of](const Options& o) {
    return OptionValue(std::string(name_of(o.*field)));
  };
  return e;
}

}  // namespace dockbench::workflow
