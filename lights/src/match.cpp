#include "dockbench/lights/match.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "assignment_search.h"
#include "dockbench/pose/symmetry.h"
#include "match_stages.h"

namespace dockbench::lights {

using namespace match_stages;

const char* MatchStatusName(MatchStatus s) {
  switch (s) {
    case MatchStatus::kOk:
      return "ok";
    case MatchStatus::kAmbiguous:
      return "ambiguous";
    case MatchStatus::kPartialObservation:
      return "partial_observation";
    case MatchStatus::kNoConsistentAssignment:
      return "no_consistent_assignment";
    case MatchStatus::kInvalidInput:
      return "invalid_input";
    case MatchStatus::kUnseenLights:
      return "unseen_lights";
    case MatchStatus::kUndecided:
      return "undecided";
  }
  return "unknown";
}

bool MatchOptions::Validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  auto finite_pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finite_pos(gate_sigmas)) return fail("gate_sigmas: must be > 0");
  if (!(centroid_sigma_px >= 0.0 && std::isfinite(centroid_sigma_px)))
    return fail("centroid_sigma_px: must be >= 0 (0: per blob)");
  if (!finite_pos(sigma_floor_px) || !finite_pos(gate_sigma_floor_px))
    return fail("sigma_floor_px / gate_sigma_floor_px: must be > 0");
  if (!(ambiguity_chi2 >= 0.0 && std::isfinite(ambiguity_chi2)))
    return fail("ambiguity_chi2: must be >= 0");
  if (!(layout_sigma_mm >= 0.0 && layout_sigma_mm <= 1e4))
    return fail("layout_sigma_mm: must be in [0, 1e4]");
  if (min_lights < 4) return fail("min_lights: a pose needs at least 4 lights");
  if (!finite_pos(colour_sigma) || !finite_pos(size_sigma))
    return fail("cue sigmas: must be > 0");
  if (!finite_pos(conic_tolerance_px) || !finite_pos(reprojection_gate_px))
    return fail("conic_tolerance_px / reprojection_gate_px: must be > 0");
  if (max_blobs < 4 || max_blobs > 64) return fail("max_blobs: must be in [4, 64]");
  if (max_hypotheses < 1) return fail("max_hypotheses: must be >= 1");
  if (attitude_prior &&
      !(attitude_prior->sigma_deg > 0.0 && std::isfinite(attitude_prior->sigma_deg) &&
        std::isfinite(attitude_prior->pitch_deg) &&
        std::isfinite(attitude_prior->roll_deg)))
    return fail("attitude_prior: finite angles and a sigma > 0");
  return true;
}

std::optional<LightMatcher> LightMatcher::Create(const CameraModel& camera,
                                                 const Layout& layout,
                                                 const MatchOptions& options,
                                                 std::string* error) {
  std::string why;
  if (!camera.Validate(&why)) {
    if (error) *error = "camera: " + why;
    return std::nullopt;
  }
  if (!layout.Validate(&why)) {
    if (error) *error = "layout: " + why;
    return std::nullopt;
  }
  if (!options.Validate(&why)) {
    if (error) *error = "match options: " + why;
    return std::nullopt;
  }
  if (layout.landmarks.size() > 64) {
    if (error) *error = "layout: more than 64 lights";
    return std::nullopt;
  }
  LightMatcher m;
  m.camera_ = camera;
  m.layout_ = layout;
  m.options_ = options;
  // The ring: lights sharing a station z (to 1 mm), the largest such group,
  // its convex-hull members in angular order about +z.
  std::map<long long, std::vector<int>> by_z;
  for (std::size_t i = 0; i < layout.landmarks.size(); ++i)
    by_z[std::llround(layout.landmarks[i].position_in_station_mm.z())].push_back(
        static_cast<int>(i));
  std::vector<int> group;
  double group_spread = -1.0;
  for (const auto& [z, members] : by_z) {
    (void)z;
    double spread = 0.0;
    for (int i : members)
      spread += layout.landmarks[i].position_in_station_mm.head<2>().norm();
    if (members.size() > group.size() ||
        (members.size() == group.size() && spread > group_spread)) {
      group = members;
      group_spread = spread;
    }
  }
  if (group.size() >= 4) {
    std::vector<cv::Point2f> pts;
    for (int i : group)
      pts.emplace_back(
          static_cast<float>(layout.landmarks[i].position_in_station_mm.x()),
          static_cast<float>(layout.landmarks[i].position_in_station_mm.y()));
    std::vector<int> hull;
    cv::convexHull(pts, hull);
    if (hull.size() >= 4) {
      for (int h : hull) m.cues_.ring.push_back(group[h]);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i : m.cues_.ring) c += layout.landmarks[i].position_in_station_mm;
      m.cues_.ring_centroid = c / static_cast<double>(m.cues_.ring.size());
      std::sort(m.cues_.ring.begin(), m.cues_.ring.end(), [&](int a, int b) {
        const Eigen::Vector3d da =
            layout.landmarks[a].position_in_station_mm - m.cues_.ring_centroid;
        const Eigen::Vector3d db =
            layout.landmarks[b].position_in_station_mm - m.cues_.ring_centroid;
        return std::atan2(da.y(), da.x()) < std::atan2(db.y(), db.x());
      });
    }
  }
  // Colour classes: only when the layout names at least two colours.
  std::map<std::string, int> classes;
  for (const auto& l : layout.landmarks)
    classes.emplace(l.colour, static_cast<int>(classes.size()));
  m.cues_.colour_class.assign(layout.landmarks.size(), -1);
  m.cues_.colour_cue = classes.size() >= 2;
  if (m.cues_.colour_cue)
    for (std::size_t i = 0; i < layout.landmarks.size(); ++i)
      m.cues_.colour_class[i] = classes[layout.landmarks[i].colour];
  // Rotations of the layout onto itself, to a hundredth of a millimetre (a
  // file's rounding, far below any layout's accuracy: the poses one
  // hypothesis lends another are then off by that, and answers are refined
  // on their own labelling). Attributes do not matter: the search scores
  // each hypothesis's own.
  constexpr double kRotationToleranceMm = 0.01;
  const SymmetryReport symmetry = FindLayoutSymmetries(layout, kRotationToleranceMm);
  for (const auto& sym : symmetry.symmetries)
    m.cues_.rotations.push_back({sym.permutation, sym.rotation, symmetry.centroid_mm});
  std::set<double> diameters;
  bool all_sized = true;
  for (const auto& l : layout.landmarks) {
    all_sized = all_sized && l.diameter_mm > 0.0;
    diameters.insert(l.diameter_mm);
  }
  m.cues_.size_cue = all_sized && diameters.size() >= 2;
  return m;
}

MatchResult LightMatcher::Match(const std::vector<Blob>& blobs, bool colour_image,
                                const std::optional<Rigid3d>& predicted) const {
  MatchResult result;
  const MatchOptions& o = options_;
  const int M = static_cast<int>(layout_.landmarks.size());
  const UsableViews usable = MakeUsableViews(camera_, blobs, o);
  const std::vector<BlobView>& views = usable.views;
  const std::vector<UnmatchedBlob>& unusable = usable.unusable;
  const int N = static_cast<int>(views.size());
  if (N < o.min_lights) {
    result.status = MatchStatus::kPartialObservation;
    result.message = std::to_string(N) + " usable blob(s), a pose needs " +
                     std::to_string(o.min_lights);
    result.unmatched = unusable;
    for (const auto& v : views)
      result.unmatched.push_back({v.index, "too few blobs for a pose"});
    return result;
  }

  AssignmentSearch search(camera_, layout_, o, cues_, colour_image, views);
  if (predicted && search.Track(*predicted)) result.method = "track";
  if (search.passing().empty()) {
    const RingSets ring_sets =
        RingCandidateSets(views, static_cast<int>(cues_.ring.size()), o);
    if (ring_sets.searched) result.method = "ring";
    search.SearchRing(ring_sets);
    if (cues_.ring.size() < 4) {
      result.method = "exhaustive";
      if (!search.SearchExhaustive()) {
        result.hypotheses = search.hypotheses();
        result.status = MatchStatus::kNoConsistentAssignment;
        result.message =
            "the layout has no ring of 4 or more coplanar lights in convex position, and "
            "an exhaustive search needs as many blobs as lights (at most 7)";
        return result;
      }
    }
    // The search screened its hypotheses (loose tolerances, the prior's cost
    // added after): what passed is refined fully and gated again.
    search.PolishPassing();
  }
  result.hypotheses = search.hypotheses();

  if (search.passing().empty()) {
    result.status = MatchStatus::kNoConsistentAssignment;
    result.message = "no assignment of " + std::to_string(N) +
                     " blob(s) to the layout passes the gate (" +
                     std::to_string(result.hypotheses) + " hypotheses" +
                     (search.truncated() ? ", search truncated" : "") + ")";
    // Every light matched with residuals of a few px, evenly spread: the
    // signature of a layout or intrinsics error, not of a wrong assignment
    // (which leaves some lights pixels off and others far off).
    const auto& failing = search.best_failing();
    if (failing && failing->matched >= std::min(M, N) && failing->matched >= 6 &&
        failing->rms_px < o.reprojection_gate_px) {
      std::ostringstream hint;
      hint.precision(3);
      hint << "; the best assignment matches " << failing->matched << " of " << M
           << " lights at RMS " << failing->rms_px
           << " px against a median gate sigma of " << search.prior_sigma_px()
           << " px: residuals that even point at the layout or the intrinsics, not the "
              "assignment (if the layout "
              "is known to a few cm only, say so: layout sigma, dockbench pose "
              "--layout-sigma)";
      result.message += hint.str();
    }
    result.unmatched = unusable;
    for (int v = 0; v < N; ++v)
      result.unmatched.push_back(
          {views[v].index, search.is_reflection(v) ? "reflection: fits the layout only "
                                                     "from behind"
                                                   : "not explained by the layout"});
    return result;
  }
  std::vector<LightAssignment> passing = search.passing();
  // Exact relabelings of a symmetric layout score the same to rounding:
  // scores equal to 1e-8 are ranked by their blobs, so that rounding does not
  // decide which of them is listed first.
  const auto rank = [](const LightAssignment& a) {
    return std::make_tuple(-a.matched, std::llround(a.score * 1e8), a.blob_of_light);
  };
  std::sort(passing.begin(), passing.end(),
            [&](const LightAssignment& a, const LightAssignment& b) {
              return rank(a) < rank(b);
            });
  std::vector<bool> is_reflection_blob(blobs.size(), false);
  result.best = ChooseLowerImage(passing, o, &is_reflection_blob);
  result.alternatives = Alternatives(passing, result.best, o);
  result.status =
      result.alternatives.empty() ? MatchStatus::kOk : MatchStatus::kAmbiguous;
  if (predicted && result.status == MatchStatus::kAmbiguous)
    ContinuityDecides(*predicted, &result);
  if (search.truncated()) result.message = "search truncated at max_hypotheses";
  const std::vector<bool> used =
      FinishPose(camera_, layout_, blobs, views, search.refine_options(),
                 search.WeightsOfLights(result.best), options_.layout_sigma_mm, &result);

  result.unmatched = unusable;
  for (int v = 0; v < N; ++v)
    if (!used[views[v].index])
      result.unmatched.push_back(
          {views[v].index, search.is_reflection(v)
                               ? "reflection: fits the layout only from behind"
                           : is_reflection_blob[views[v].index]
                               ? "reflection: a second image of the station above it"
                               : "not explained by the layout"});
  return result;
}

std::optional<MatchResult> LightMatcher::Extend(
    const std::vector<Blob>& blobs, bool colour_image, const MatchResult& base,
    const std::vector<std::pair<int, int>>& added) const {
  const int M = static_cast<int>(layout_.landmarks.size());
  if (!base.ok() || static_cast<int>(base.best.blob_of_light.size()) != M ||
      added.empty())
    return std::nullopt;
  const UsableViews usable = MakeUsableViews(camera_, blobs, options_);
  const std::vector<BlobView>& views = usable.views;
  std::vector<int> view_of_blob(blobs.size(), -1);
  for (int v = 0; v < static_cast<int>(views.size()); ++v)
    view_of_blob[views[v].index] = v;
  std::vector<int> blob_of_light = base.best.blob_of_light;
  for (const auto& [light, blob] : added) {
    if (light < 0 || light >= M || blob_of_light[light] >= 0 || blob < 0 ||
        blob >= static_cast<int>(blobs.size()))
      return std::nullopt;
    blob_of_light[light] = blob;
  }
  std::vector<std::pair<int, int>> pairs;
  for (int l = 0; l < M; ++l) {
    if (blob_of_light[l] < 0) continue;
    const int v = blob_of_light[l] < static_cast<int>(view_of_blob.size())
                      ? view_of_blob[blob_of_light[l]]
                      : -1;
    if (v < 0) return std::nullopt;
    pairs.push_back({l, v});
  }
  AssignmentSearch search(camera_, layout_, options_, cues_, colour_image, views);
  LightAssignment a;
  if (!search.Score(pairs, base.best.cam_from_station,
                    AssignmentSearch::ScoreMode::kRefine, &a) ||
      !search.LitSide(a.cam_from_station))
    return std::nullopt;
  MatchResult result;
  result.status = MatchStatus::kOk;
  result.message = base.message;
  result.method = base.method;
  result.hypotheses = base.hypotheses;
  result.best = a;
  const std::vector<bool> used =
      FinishPose(camera_, layout_, blobs, views, search.refine_options(),
                 search.WeightsOfLights(result.best), options_.layout_sigma_mm, &result);
  // base's reasons where it gave one (a reflection, say); a blob base's own
  // assignment used and this one does not is unexplained.
  result.unmatched = usable.unusable;
  for (const BlobView& v : views) {
    if (used[v.index]) continue;
    UnmatchedBlob u{v.index, "not explained by the layout"};
    for (const UnmatchedBlob& b : base.unmatched)
      if (b.blob == v.index) u.reason = b.reason;
    result.unmatched.push_back(u);
  }
  return result;
}

}  // namespace dockbench::lights
