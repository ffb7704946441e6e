// The studies' override tables (workflow/study_request.h).
#include "dockbench/workflow/study_request.h"

#include <gtest/gtest.h>

#include "option_table_check.h"

namespace dockbench::workflow {
namespace {

TEST(StudyOverrideTables, EachOverrideHasOneFlagOneKeywordAndSetsItsField) {
  testing::ExpectEachEntrySetsItsFieldOnly(GroundStudyOverrideTable());
  testing::ExpectEachEntrySetsItsFieldOnly(LayoutCheckOverrideTable());
  // Every field but `given`.
  EXPECT_EQ(GroundStudyOverrideTable().size(), 4u);
  EXPECT_EQ(LayoutCheckOverrideTable().size(), 3u);
}

groundtest::Study SmallStudy() {
  groundtest::Study study;
  study.cases.resize(2);
  study.settings.trials = 10;
  study.settings.seed = 5;
  return study;
}

template <class Overrides, class Table>
void Give(const Table& table, const std::string& flag, const OptionValue& value,
          Overrides* o) {
  for (const auto& e : table)
    if (e.flag == flag) {
      std::string error;
      ASSERT_TRUE(ApplyOption(e, value, false, o, &error)) << error;
      return;
    }
  FAIL() << flag;
}

TEST(GroundStudyOverrides, OnlyWhatIsGivenReplacesTheStudysSettings) {
  groundtest::Study study = SmallStudy();
  std::string error;
  ASSERT_TRUE(GroundStudyOverrides{}.ApplyTo(&study, false, &error)) << error;
  EXPECT_EQ(study.settings.trials, 10);
  EXPECT_EQ(study.settings.seed, 5u);
  EXPECT_EQ(study.settings.noise_levels_px, (std::vector<double>{0.0, 3.0, 5.0}));

  GroundStudyOverrides o;
  Give(GroundStudyOverrideTable(), "--seed", std::uint64_t{0}, &o);
  Give(GroundStudyOverrideTable(), "--noise-levels", std::vector<double>{1.0}, &o);
  ASSERT_TRUE(o.ApplyTo(&study, false, &error)) << error;
  EXPECT_EQ(study.settings.seed, 0u);  // a given 0 is a seed, not "not given"
  EXPECT_EQ(study.settings.trials, 10);
  EXPECT_EQ(study.settings.noise_levels_px, std::vector<double>{1.0});
}

TEST(GroundStudyOverrides, ABadOverrideIsNamedByFlagOrKeyword) {
  struct Case {
    std::string flag;
    OptionValue value;
    std::string by_flag, by_keyword;
  };
  const std::vector<Case> cases = {
      {"--trials", 0, "--trials: must be in [1, 1e7]", "trials: must be in [1, 1e7]"},
      {"--threads", -1, "--threads: must be in [0, 1024] (0: all cores)",
       "threads: must be in [0, 1024] (0: all cores)"},
      {"--noise-levels", std::vector<double>{}, "--noise-levels: give at least one level",
       "noise_levels_px: give at least one level"},
      {"--noise-levels", std::vector<double>{1.0, -2.0},
       "--noise-levels: levels must be >= 0 px",
       "noise_levels_px: levels must be >= 0 px"},
  };
  for (const Case& c : cases) {
    GroundStudyOverrides o;
    Give(GroundStudyOverrideTable(), c.flag, c.value, &o);
    groundtest::Study study = SmallStudy();
    std::string error;
    EXPECT_FALSE(o.ApplyTo(&study, false, &error));
    EXPECT_EQ(error, c.by_flag);
    EXPECT_FALSE(o.ApplyTo(&study, true, &error));
    EXPECT_EQ(error, c.by_keyword);
  }
  // Too large a study after --trials names the override and its value.
  GroundStudyOverrides o;
  Give(GroundStudyOverrideTable(), "--trials", kMaxStudyTrials, &o);
  groundtest::Study study = SmallStudy();
  std::string error;
  EXPECT_FALSE(o.ApplyTo(&study, true, &error));
  EXPECT_EQ(error.rfind("trials 10000000: ", 0), 0u) << error;
}

TEST(LayoutCheckOverrides, ReplaceTheEnvelopesTrialsAndSeedWhenGiven) {
  layout::Envelope envelope;
  envelope.trials_per_cell = 50;
  envelope.seed = 9;
  std::string error;
  ASSERT_TRUE(LayoutCheckOverrides{}.ApplyTo(&envelope, false, &error)) << error;
  EXPECT_EQ(envelope.trials_per_cell, 50);
  EXPECT_EQ(envelope.seed, 9u);
  LayoutCheckOverrides o;
  Give(LayoutCheckOverrideTable(), "--trials", 3, &o);
  Give(LayoutCheckOverrideTable(), "--seed", std::uint64_t{0}, &o);
  ASSERT_TRUE(o.ApplyTo(&envelope, false, &error)) << error;
  EXPECT_EQ(envelope.trials_per_cell, 3);
  EXPECT_EQ(envelope.seed, 0u);
  Give(LayoutCheckOverrideTable(), "--trials", 0, &o);
  EXPECT_FALSE(o.ApplyTo(&envelope, true, &error));
  EXPECT_EQ(error, "trials: must be in [1, 1e7]");
}

}  // namespace
}  // namespace dockbench::workflow
