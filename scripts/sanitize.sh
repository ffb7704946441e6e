#!/usr/bin/env bash
# One clang build with AddressSanitizer + UndefinedBehaviorSanitizer in
# build-san/: the quick test suite runs there, and scripts/fuzz.sh reuses the
# same build for the libFuzzer targets.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/configure-san.sh
cmake --build build-san -j2 >> build-san.log 2>&1 || { tail -n 60 build-san.log; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Some tests run in the Release suite only, to keep CI under 20 minutes on
# 2 cores: three statistics and determinism checks of the ground study and
# the robustness study and the centroid-statistics test (10-20 s each here;
# their code runs under the sanitizers in the smaller tests and CLI tests of
# the same studies and of detection), the flat-port calib-water CLI test
# (its solver runs here in Refractive.FlatPortDistanceFromProjectedCorners,
# the command in the dome's CLI test), the stated-layout-error match on a
# rendered 1280 x 960 frame (its gate code runs here in the matcher's other
# tests) and the layout-fit CLI test on eight rendered frames (the fit runs
# here in LayoutFit.*), the ChArUco real-data calibration (its detection and
# solver run here in CalibAir.* on the bundled ChArUco views) and the test
# that every pose image option changes the output (the options' code runs
# here in PoseFrames.* and the other CLI pose tests); and two long ones (the
# output-safety run of every command: its file handling runs here in the
# other OutputSafetyTest and OutputSetTest tests; calibration on many views:
# the same code runs here in the other CalibAir tests); and, 10-13 s each
# here, the CLI's study overrides (their tables run here in
# StudyOverrideTables.*, GroundStudyOverrides.*, LayoutCheckOverrides.*),
# the robustness table's determinism (its frames' scoring runs here in
# Robustness.AnAmbiguousOrTurnedPoseIsNotCorrect, the command in the output
# safety tests)
# and the rendered approach through the frame poser (the filter runs here in
# Tracker.* and the other PoseFilter tests).
ctest --test-dir build-san --output-on-failure -j2 -L quick \
  -E '^(GroundStudy\.StatisticsFollowTheNoise|GroundStudy\.ReportIsByteIdenticalForAnyThreadCount|Robustness\.StudyRunsAndUndeformedFramesAreCorrect|Detect\.CentroidsAreSubPixelAndTheirSigmaIsRealistic|CliTest\.CalibWaterModelsAndPoseThroughThePort|Match\.AStatedLayoutErrorAdmitsTheRightAssignment|CliTest\.LayoutFitFromRenderedFramesAndBadInput|CalibAirRealData\.CharucoCam1AndCam2|CliTest\.EveryImageModeOptionChangesTheOutput|OutputSafetyTest\.ARunAddsItsOutputsAndChangesNothingElse|CalibAir\.ManyViewsKeepTheSigmasAndSayWhyTheMapIsMissing|CliTest\.TheStudyAndTheLayoutCheckTakeTheOverridesPythonDoes|CliTest\.RobustnessTableIsDeterministic|PoseFilter\.RenderedApproachThroughTheFramePoser)$'
