// The light matcher's stages (match.h), internal to the library: each a
// function of its inputs so that it can be tested alone
// (tests/lights/match_stages_test.cpp); the search itself is
// AssignmentSearch (assignment_search.h). LightMatcher::Match runs them in
// order: usable views, tracking from the prediction, the ring's candidate
// sets, the assignment search on them (with its drop-one retry and the
// exhaustive search for layouts without a ring), the lower of two images,
// the alternatives, continuity, and the final pose with its covariance.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <numeric>
#include <optional>
#include <set>
#include <vector>

#include "dockbench/lights/detect.h"
#include "dockbench/lights/match.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/refine.h"

namespace dockbench::lights::match_stages {

struct BlobView {
  int index = 0;                   // into the caller's blob list
  Eigen::Vector2d pixel;           // as detected (distorted)
  Eigen::Vector2d ideal;           // undistorted, in pixels of an ideal pinhole
  double sigma = 0.1;              // for the covariance
  double gate_sigma = 0.25;        // for the gate and the scores
  Eigen::Vector2d colour_feature;  // log(G/B), log(R/B)
  double size_feature = 0.0;       // log sqrt(area)
};

// log(G/B), log(R/B) of a blob's mean colour, the darkest channels clipped
// at 5 % of the strongest.
Eigen::Vector2d ColourFeature(const Eigen::Vector3d& bgr);
inline std::uint64_t Bit(int i) { return std::uint64_t{1} << i; }
long long Binomial(int n, int k);

// Calls f(indices) for every k-combination of 0..n-1 in lexicographic order;
// stops when f returns false.
template <typename F>
void ForEachCombination(int n, int k, F&& f) {
  if (k > n || k <= 0) return;
  std::vector<int> c(k);
  std::iota(c.begin(), c.end(), 0);
  while (true) {
    if (!f(c)) return;
    int i = k - 1;
    while (i >= 0 && c[i] == n - k + i) --i;
    if (i < 0) return;
    ++c[i];
    for (int j = i + 1; j < k; ++j) c[j] = c[j - 1] + 1;
  }
}

// Orders blob views by angle about their mean (image u right, v down).
std::vector<int> OrderByAngle(const std::vector<BlobView>& views,
                              std::vector<int> members);
// Whether the members' ideal pixels are the corners of their convex hull.
bool ConvexPosition(const std::vector<BlobView>& views, const std::vector<int>& members);

// Of two images of the station on disjoint blobs, the lower (the station
// below its reflection) may have lost a light or two the reflection kept: a
// lamp or glint merged into it, a light at the border. It competes with up
// to a quarter fewer lights than the most any assignment explains.
int FewestForTheLowerImage(int most, const MatchOptions& o);

// The blobs (caller's indices) an assignment uses.
std::set<int> BlobSet(const LightAssignment& a);
bool Disjoint(const LightAssignment& a, const LightAssignment& b);

// Stage 1: the blobs the search can use, each with its ideal (undistorted)
// pixel, sigmas and cues; the others with the reason (beyond max_blobs,
// non-finite, outside the image or the camera model's valid region).
struct UsableViews {
  std::vector<BlobView> views;
  std::vector<UnmatchedBlob> unusable;
};
UsableViews MakeUsableViews(const CameraModel& camera, const std::vector<Blob>& blobs,
                            const MatchOptions& o);

// Stage 2: sets of views (indices into views, largest first) that can be the
// ring of ring_size lights: the blobs on one ellipse through five of them
// (at most 16 distinct ellipses), or, for a ring of 4 or few blobs, every 4
// views in convex position. searched: whether a ring search applied.
struct RingSets {
  std::vector<std::vector<int>> sets;
  bool searched = false;
};
RingSets RingCandidateSets(const std::vector<BlobView>& views, int ring_size,
                           const MatchOptions& o);

// Stage 4: of the passing assignments (best first), the best, or the lower
// of two disjoint images (prefer_lower_of_two_images; down is the camera's +y
// turned by the attitude prior); the blobs of the upper one are marked in
// is_reflection_blob (sized to the caller's blob list).
LightAssignment ChooseLowerImage(const std::vector<LightAssignment>& passing,
                                 const MatchOptions& o,
                                 std::vector<bool>* is_reflection_blob);
// Other assignments of as many lights, on shared blobs, within
// ambiguity_chi2 of the best's score.
std::vector<LightAssignment> Alternatives(const std::vector<LightAssignment>& passing,
                                          const LightAssignment& best,
                                          const MatchOptions& o);
// Tracking: of an ambiguous result, the one assignment within 10 degrees of
// the predicted rotation, when there is exactly one, becomes the result (ok).
void ContinuityDecides(const Rigid3d& predicted, MatchResult* result);

// Stage 5: result->estimate for result->best: its pose, the refined mirror
// candidate of a planar set and their cost ratio (both with the matched
// lights' weight_of_light, per landmark in layout order: the search's
// weights), and the covariance with each matched centroid's own sigma
// through those weights (ComputeWeightedPoseCovariance; their RMS in
// result->pixel_sigma_px) and the layout's error (layout_sigma_mm). Returns
// which of the caller's blobs the best assignment uses.
std::vector<bool> FinishPose(const CameraModel& camera, const Layout& layout,
                             const std::vector<Blob>& blobs,
                             const std::vector<BlobView>& views,
                             const RefineOptions& refine_options,
                             const std::vector<double>& weight_of_light,
                             double layout_sigma_mm, MatchResult* result);

}  // namespace dockbench::lights::match_stages
