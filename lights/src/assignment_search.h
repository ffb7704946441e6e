// Stage 3 of the light matcher (match_stages.h): the search for assignments
// of blob views to the layout's lights that pass the gate, internal to the
// library. Hypotheses come from the tracking prediction, from the ring's
// candidate sets (each set in its cyclic order against every rotation and
// subset of the ring, then each set less one blob) or, for layouts without a
// ring, from every permutation. Each hypothesis is posed, completed by
// reprojection and scored; what passes is collected, what fails best is kept
// for the message. One object per Match call: it holds the call's state.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "dockbench/lights/match.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"
#include "match_stages.h"

namespace dockbench::lights::match_stages {

// A (landmark, view) pair: landmark index into the layout, view index into
// the views.
using LightViewPair = std::pair<int, int>;

class AssignmentSearch {
 public:
  // views must have at least one element; camera, layout, cues and views
  // must outlive the search. colour_image: whether the blobs' colours mean
  // anything (the layout's colour cue is used only then).
  AssignmentSearch(const CameraModel& camera, const Layout& layout, const MatchOptions& o,
                   const LayoutCues& cues, bool colour_image,
                   const std::vector<BlobView>& views);

  // The options the hypotheses are posed and refined with: screening
  // tolerances (solver_tolerances.h) and no attitude prior, whose cost is
  // added at the pose found (so that hypotheses that differ by a rotation of
  // the layout share their poses); and the options answers are refined with,
  // the prior in (weighted like one median centroid), full tolerances.
  const PoseEstimatorOptions& estimator_options() const { return estimator_options_; }
  const RefineOptions& refine_options() const { return refine_options_; }
  double prior_sigma_px() const { return prior_sigma_px_; }

  // Whether a camera at cam_from_station sees the lit side of the ring
  // (always, unless require_lit_side).
  bool LitSide(const Rigid3d& cam_from_station) const;
  // A pair's gate variance (px^2): the centroid's, and the stated layout
  // error seen at the light's depth under pose.
  double GateVariance(int view, const Eigen::Vector3d& p_station,
                      const Rigid3d& pose) const;
  // The pair's weight in the refinements (RefinePose's weights): the median
  // gate sigma over the pair's, so that they minimise the gate's chi-square
  // (with the prior, the score) and a light known less well (a cut one, a
  // far one under a stated layout error) pulls the pose less.
  double Weight(int view, const Eigen::Vector3d& p_station, const Rigid3d& pose) const {
    return prior_sigma_px_ / std::sqrt(GateVariance(view, p_station, pose));
  }
  // Weight of each landmark's pair in a (at its pose), layout order; 1 where
  // unmatched. For FinishPose.
  std::vector<double> WeightsOfLights(const LightAssignment& a) const;

  // Adds, for each landmark not yet paired, the nearest free view within
  // gate_px of its projection under pose (widened by the layout error).
  void AddByReprojection(const Rigid3d& pose, std::vector<LightViewPair>* pairs,
                         double gate_px) const;
  enum class ScoreMode {
    kEvaluate,  // start is already the pairs' refined pose: evaluated, prior in
    kScreen,    // refined with the hypotheses' tolerances, the prior left out
    kRefine,    // refined fully with the prior, as an answer reports it
  };
  // Scores a complete set of pairs from start (mode): chi2 against the gate,
  // cue and prior costs. Returns whether it passes; *out is filled whenever
  // the refinement is usable. A failing lit-side assignment may become
  // best_failing().
  bool Score(const std::vector<LightViewPair>& pairs, const Rigid3d& start,
             ScoreMode mode, LightAssignment* out);
  // Every passing assignment refined fully on its pairs (the prior in) and
  // scored again, as an answer reports it; those that fail then are dropped.
  void PolishPassing();
  // One hypothesis (lights[i] seen in view_ids[i]): posed, completed by
  // reprojection, scored, kept when it passes and is new. A hypothesis that
  // fits only from behind marks its views as a reflection. Returns false when
  // the hypothesis budget (max_hypotheses) is spent.
  bool Evaluate(const std::vector<int>& lights, const std::vector<int>& view_ids);

  // The prediction's reprojection decides the pairs; true when that passes.
  bool Track(const Rigid3d& predicted);
  // Every ring candidate set, then (when nothing passed, or to find the
  // lower of two images) each set less one blob.
  void SearchRing(const RingSets& ring_sets);
  // Every permutation of as many views as lights (layouts without a ring);
  // false when that is not possible (views != lights or more than 7).
  bool SearchExhaustive();

  const std::vector<LightAssignment>& passing() const { return passing_; }
  const std::optional<LightAssignment>& best_failing() const { return best_failing_; }
  bool is_reflection(int view) const { return reflection_[view]; }
  int hypotheses() const { return hypotheses_; }
  bool truncated() const { return truncated_; }

 private:
  void AddPassing(const LightAssignment& a);
  // The (landmark, view) pairs of an assignment's blobs.
  std::vector<LightViewPair> PairsOf(const LightAssignment& a) const;
  // Whether a set of views uses a blob of an assignment that passed.
  bool SharesAPassingBlob(const std::vector<int>& set) const;
  // Every assignment of a set of views, in their cyclic order, to the ring
  // that keeps the order: which ring positions are seen, and the rotation.
  void TryRingSet(const std::vector<int>& set);
  double LayoutErrorPx(double depth_mm) const;
  // The lit-side pose of a hypothesis with the least cost, the prior's
  // included, of the reprojection minima in poses (nullptr: none).
  const Rigid3d* LeastCostLitSide(const std::vector<Rigid3d>& poses,
                                  const std::vector<Eigen::Vector3d>& P,
                                  const std::vector<Eigen::Vector2d>& px) const;
  // The reprojection minima of a hypothesis (best first; empty when it
  // cannot be posed): from the family's shared ones when a rotation of the
  // layout relates it to a hypothesis posed before on the same views.
  std::vector<Rigid3d> Minima(const std::vector<int>& lights,
                              const std::vector<Eigen::Vector3d>& P,
                              const std::vector<Eigen::Vector2d>& px);

  const CameraModel& camera_;
  const Layout& layout_;
  const MatchOptions& o_;
  const LayoutCues& cues_;
  const std::vector<BlobView>& views_;
  bool colour_cue_ = false, size_cue_ = false;  // the cues this search uses
  PoseEstimatorOptions estimator_options_;
  RefineOptions refine_options_;
  double prior_sigma_px_ = 0.0;
  double focal_px_ = 0.0;
  std::vector<LightAssignment> passing_;
  std::set<std::vector<int>> seen_;  // blob_of_light of each passing assignment
  std::set<int> passing_blobs_;      // the blobs they use
  std::optional<LightAssignment> best_failing_;
  std::vector<bool> reflection_;
  // The minima of each family of hypotheses on the current views (ring
  // search: one set of views at a time), keyed by the family's least member
  // and in its labelling; share_minima_: whether to use it.
  std::map<std::vector<int>, std::vector<Rigid3d>> family_minima_;
  bool share_minima_ = false;
  int hypotheses_ = 0;
  bool truncated_ = false;
};

}  // namespace dockbench::lights::match_stages
