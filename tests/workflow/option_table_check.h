// What every job's option table (workflow/option_table.h) must hold, checked
// the same way for each: one flag and one keyword per entry, a help, and
// setting a value other than the default reaches the entry's field, is
// recorded as given and changes nothing else.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>

#include "dockbench/workflow/option_table.h"

namespace dockbench::workflow::testing {

// A value of the entry's kind other than its default.
template <class Options>
OptionValue OtherValue(const OptionEntry<Options>& e) {
  const OptionValue current = e.get(Options{});
  switch (e.kind) {
    case OptionKind::kSwitch:
      return e.switch_sets;
    case OptionKind::kInt:
      return std::get<int>(current) + 7;
    case OptionKind::kReal:
      return std::get<double>(current) + 1.25;
    case OptionKind::kSeed:
      return std::get<std::uint64_t>(current) + 12345;
    case OptionKind::kText:
      return std::string("other.yaml");
    case OptionKind::kChoice:
      for (const auto& c : e.choices)
        if (c != std::get<std::string>(current)) return c;
      break;
    case OptionKind::kInts: {
      std::vector<int> v;
      for (int i = 0; i < (e.count > 0 ? e.count : 2); ++i) v.push_back(10 * (i + 1));
      return v;
    }
    case OptionKind::kReals: {
      std::vector<double> v;
      for (int i = 0; i < (e.count > 0 ? e.count : 2); ++i) v.push_back(1.5 * (i + 1));
      return v;
    }
  }
  return current;
}

inline bool IsKeyword(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  return true;
}

template <class Options>
void ExpectEachEntrySetsItsFieldOnly(const OptionTable<Options>& table) {
  std::set<std::string> flags, keywords;
  for (const auto& e : table) {
    EXPECT_EQ(e.flag.rfind("--", 0), 0u) << e.flag;
    EXPECT_TRUE(IsKeyword(e.keyword)) << e.keyword;
    EXPECT_FALSE(e.help.empty()) << e.flag;
    EXPECT_TRUE(flags.insert(e.flag).second) << "two entries of " << e.flag;
    EXPECT_TRUE(keywords.insert(e.keyword).second) << "two entries of " << e.keyword;
    if (e.kind == OptionKind::kChoice) {
      EXPECT_GE(e.choices.size(), 2u) << e.flag;
    }
    Options o;
    std::string error;
    const OptionValue other = OtherValue(e);
    ASSERT_TRUE(ApplyOption(e, other, false, &o, &error)) << e.flag << ": " << error;
    EXPECT_EQ(e.get(o), other) << e.flag;
    EXPECT_NE(e.get(o), e.get(Options{})) << e.flag;
    EXPECT_EQ(o.given, std::set<std::string>{e.flag});
    for (const auto& rest : table) {
      if (rest.flag == e.flag) continue;
      EXPECT_EQ(rest.get(o), rest.get(Options{})) << rest.flag;
    }
  }
}

}  // namespace dockbench::workflow::testing
