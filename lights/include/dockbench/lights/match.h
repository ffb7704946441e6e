// Correspondence: which blob is which light of the layout, and the pose that
// goes with it.
//
// The search is built on the ring: the largest group of coplanar lights in
// convex position (for the paper's station, all eight). Seen from the side
// the lights face (station -z; the only side they can be seen from), a
// perspective image keeps their cyclic order, so an assignment of an ordered
// set of L blobs to the ring is fixed by a rotation and, when L < K lights
// are seen, by which K - L are missing. Candidate blob sets are the inlier
// sets of conics through five blobs (a circle of lights images to a conic;
// spurious blobs off it drop out), or convex 4-subsets for rings of four.
// Each hypothesis is solved with RPnP + refinement (estimate.h), the other
// lights (off the ring) are added by reprojection, and it is gated by a
// chi-square test on the reprojection error in units of each centroid's
// sigma. Hypotheses whose only consistent pose sees the lights from behind
// are rejected (a reflection of a chiral layout fits only that way); the
// reflection of a mirror-symmetric one is handled by prefer_lower_of_two_images.
//
// Cues that break the ring's symmetry, used when the layout has them: light
// colours (a distinguished colour: lights of one colour must look alike in
// log colour ratios, scored as within-class scatter), light sizes
// (diameter_mm, the same way on blob size), an attitude
// prior (pitch and roll from the vehicle), and a predicted pose (tracking).
// When assignments that differ still explain the image within
// ambiguity_chi2 of each other the result says so (kAmbiguous) and lists
// them: a symmetric ring's roll is not observable.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/lights/detect.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/refine.h"

namespace dockbench::lights {

struct MatchOptions {
  // Gate: chi2 <= the chi-square quantile of 2n - 6 degrees of freedom at
  // this one-sided normal deviate (Wilson-Hilferty); 3.09 ~ p = 0.999.
  double gate_sigmas = 3.09;
  // Centroid sigma for the covariance; 0 takes each blob's own (detect.h),
  // floored at sigma_floor_px.
  double centroid_sigma_px = 0.0;
  double sigma_floor_px = 0.02;
  // The gate and the scores use the sigma above floored at this: a real
  // image has model errors (lens, blob asymmetry) a synthetic one lacks,
  // and a gate at the photon-noise sigma would reject correct assignments.
  double gate_sigma_floor_px = 0.25;
  // How well the layout is known (1-sigma per light and axis, mm): a drawing
  // a few centimetres off puts every residual at several pixels, and a gate
  // on centroid noise alone would reject the right assignment. Its pixel
  // equivalent at each light's depth (focal x sigma / depth) is added in
  // quadrature to the centroid sigma in the gate and the scores. 0: exact.
  double layout_sigma_mm = 0.0;
  // Alternatives within this of the best score (chi-square units) make the
  // result ambiguous.
  double ambiguity_chi2 = 9.0;
  int min_lights = 4;
  bool require_lit_side = true;
  bool use_colour = true;
  bool use_size = true;
  double colour_sigma = 0.1;  // log colour ratio
  double size_sigma = 0.3;    // log blob size
  double conic_tolerance_px = 3.0;
  // Lights off the ring (and lights tracked from a prediction) are matched
  // to the nearest blob within this radius of their reprojection.
  double reprojection_gate_px = 8.0;
  std::optional<AttitudePrior> attitude_prior;
  // A station's reflection in the water surface is a second, complete image
  // of it, and a layout that is mirror symmetric about a horizontal axis (a
  // ring) fits it as well as the station. The surface is always above:
  // of two consistent images on disjoint blobs keep the lower one ("down" is
  // the camera's +y, turned by the attitude prior when there is one), also
  // when it explains up to a quarter fewer lights than the upper one.
  bool prefer_lower_of_two_images = true;
  int max_blobs = 40;  // brightest blobs considered
  int max_hypotheses = 20000;

  bool Validate(std::string* error) const;
};

struct LightAssignment {
  std::vector<int>
      blob_of_light;  // per layout landmark (layout order), -1 when not matched
  Rigid3d cam_from_station;
  int matched = 0;
  double chi2 = 0.0;      // reprojection, in sigma units
  int dof = 0;            // 2 matched - 6
  double cue_cost = 0.0;  // colour and size terms
  double prior_cost = 0.0;
  double score = 0.0;  // chi2 + cue_cost + prior_cost
  double rms_px = 0.0;
};

enum class MatchStatus {
  kOk,
  kAmbiguous,           // best pose given, alternatives explain the image as well
  kPartialObservation,  // fewer usable blobs than min_lights: no pose
  kNoConsistentAssignment,
  kInvalidInput,
  // The best assignment's pose puts lights in clear view that the image
  // does not show (unseen_lights.h): not the station. No pose.
  kUnseenLights,
  // Ambiguous, and the alternatives put the station too far apart to steer
  // by (ambiguity_spread.h). No pose; the alternatives are kept.
  kUndecided,
};
const char* MatchStatusName(MatchStatus status);
// Its shared outcome (pose/outcome.h); ambiguous is no_result, as ok() is
// false for it (has_pose() says a pose is given).
Outcome OutcomeOf(MatchStatus status);

struct UnmatchedBlob {
  int blob = 0;        // index into the blob list given to Match
  std::string reason;  // "reflection (fits the layout only from behind)", "not on the
                       // layout", ...
};

struct MatchResult {
  MatchStatus status = MatchStatus::kNoConsistentAssignment;
  std::string message;
  LightAssignment best;
  std::vector<LightAssignment> alternatives;  // ambiguous ones, best first
  std::vector<UnmatchedBlob> unmatched;
  PoseEstimate estimate;        // of best, with its covariance (pixel sigma below)
  double pixel_sigma_px = 0.0;  // RMS of the matched centroids' sigmas
  std::string method;           // "track", "ring", "ring+track", "exhaustive"
  int hypotheses = 0;
  // ok(): one assignment explains the image (status kOk), as ok() means on
  // every dockbench result. has_pose(): a pose is given, also when it is
  // ambiguous (its identities one of several; see alternatives).
  bool ok() const { return status == MatchStatus::kOk; }
  bool has_pose() const {
    return status == MatchStatus::kOk || status == MatchStatus::kAmbiguous;
  }
};

// A rotation of the layout onto itself (to rounding): light i lands on light
// permutation[i], p -> centroid_mm + rotation (p - centroid_mm) in the
// station frame. Hypotheses that differ by one have the same reprojection
// minima, turned: the search poses one of each family.
struct LayoutRotation {
  std::vector<int> permutation;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();
};

// What the matcher derives from the layout once: its ring (landmark indices
// in angular order), the side the station is lit from, the cues its lights
// offer and its rotations onto itself.
struct LayoutCues {
  std::vector<int> ring;
  Eigen::Vector3d ring_centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d ring_normal = Eigen::Vector3d::UnitZ();  // towards station +z
  std::vector<int> colour_class;                           // per landmark; -1 without
  bool colour_cue = false;                // the layout names at least two colours
  bool size_cue = false;                  // the layout has lights of different sizes
  std::vector<LayoutRotation> rotations;  // non-identity, geometry only
};

class LightMatcher {
 public:
  // Checks the camera, layout and options once; nullopt with *error otherwise.
  static std::optional<LightMatcher> Create(const CameraModel& camera,
                                            const Layout& layout,
                                            const MatchOptions& options,
                                            std::string* error);

  // colour_image: whether blob colours are meaningful. predicted: a pose to
  // track from (the previous frame's).
  MatchResult Match(const std::vector<Blob>& blobs, bool colour_image,
                    const std::optional<Rigid3d>& predicted = std::nullopt) const;

  // base (an ok result on a prefix of blobs) with more lights: its pairs and
  // each (landmark index, blob index) of added, refined from its pose and
  // gated as an answer is (the second look, second_look.h). nullopt when that
  // does not pass, when a blob is not usable, or when base is not ok.
  std::optional<MatchResult> Extend(const std::vector<Blob>& blobs, bool colour_image,
                                    const MatchResult& base,
                                    const std::vector<std::pair<int, int>>& added) const;

  // Landmark indices in cyclic order.
  const std::vector<int>& ring() const { return cues_.ring; }
  const LayoutCues& cues() const { return cues_; }

 private:
  LightMatcher() = default;
  CameraModel camera_;
  Layout layout_;
  MatchOptions options_;
  LayoutCues cues_;
};

}  // namespace dockbench::lights
