#include "dockbench/lights/match.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <sstream>

#include "conic.h"
#include "dockbench/pose/chi_square.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/euler.h"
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
      for (int h : hull) m.ring_.push_back(group[h]);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i : m.ring_) c += layout.landmarks[i].position_in_station_mm;
      m.ring_centroid_ = c / static_cast<double>(m.ring_.size());
      std::sort(m.ring_.begin(), m.ring_.end(), [&](int a, int b) {
        const Eigen::Vector3d da =
            layout.landmarks[a].position_in_station_mm - m.ring_centroid_;
        const Eigen::Vector3d db =
            layout.landmarks[b].position_in_station_mm - m.ring_centroid_;
        return std::atan2(da.y(), da.x()) < std::atan2(db.y(), db.x());
      });
    }
  }
  // Colour classes: only when the layout names at least two colours.
  std::map<std::string, int> classes;
  for (const auto& l : layout.landmarks)
    classes.emplace(l.colour, static_cast<int>(classes.size()));
  m.colour_class_.assign(layout.landmarks.size(), -1);
  m.colour_cue_ = classes.size() >= 2;
  if (m.colour_cue_)
    for (std::size_t i = 0; i < layout.landmarks.size(); ++i)
      m.colour_class_[i] = classes[layout.landmarks[i].colour];
  std::set<double> diameters;
  bool all_sized = true;
  for (const auto& l : layout.landmarks) {
    all_sized = all_sized && l.diameter_mm > 0.0;
    diameters.insert(l.diameter_mm);
  }
  m.size_cue_ = all_sized && diameters.size() >= 2;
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

  const bool colour_cue = o.use_colour && colour_image && colour_cue_;
  const bool size_cue = o.use_size && size_cue_;
  PoseEstimatorOptions eo;
  eo.consistency_gate_sigmas =
      0.0;  // the assignment gate (chi2 with the centroid sigmas) decides
  eo.compute_covariance = false;
  eo.refine_options.attitude_prior = o.attitude_prior;
  // The prior weighs like one centroid: its residual is in that sigma.
  std::vector<double> sigmas;
  for (const auto& v : views) sigmas.push_back(v.gate_sigma);
  std::nth_element(sigmas.begin(), sigmas.begin() + N / 2, sigmas.end());
  const double prior_sigma_px = sigmas[N / 2];
  eo.refine_options.prior_pixel_sigma_px = prior_sigma_px;
  std::vector<bool> reflection(N, false);
  // A pair's gate variance: the centroid's, and the layout's error seen at
  // the light's depth under `pose`.
  const double focal_px = std::sqrt(camera_.fx_px * camera_.fy_px);
  // The layout's error in pixels at a light's depth (mm), one sigma.
  auto layout_error_px = [&](double depth_mm) {
    return focal_px * o.layout_sigma_mm / std::max(depth_mm, 1.0);
  };
  auto gate_variance = [&](int view, const Eigen::Vector3d& p_station,
                           const Rigid3d& pose) {
    const double s = views[view].gate_sigma;
    if (!(o.layout_sigma_mm > 0.0)) return s * s;
    const double l = layout_error_px((pose * p_station).z());
    return s * s + l * l;
  };
  // The failing assignment with the most lights and then the least chi2:
  // what the message says when nothing passes.
  std::optional<LightAssignment> best_failing;

  auto lit_side = [&](const Rigid3d& cam_from_station) {
    if (!o.require_lit_side) return true;
    const Eigen::Vector3d camera_in_station = cam_from_station.Inverse().translation;
    return (camera_in_station - ring_centroid_).dot(ring_normal_) < 0.0;
  };

  // Scores a complete set of (landmark, view) pairs from a starting pose,
  // refined on them unless it is already their refined pose.
  auto score = [&](const std::vector<std::pair<int, int>>& pairs, const Rigid3d& start,
                   bool refine, LightAssignment* out) -> bool {
    std::vector<Eigen::Vector3d> P;
    std::vector<Eigen::Vector2d> px;
    for (const auto& [l, v] : pairs) {
      P.push_back(layout_.landmarks[l].position_in_station_mm);
      px.push_back(views[v].pixel);
    }
    const RefineResult r = refine
                               ? RefinePose(camera_, P, px, start, eo.refine_options)
                               : EvaluatePose(camera_, P, px, start, eo.refine_options);
    if (!r.usable) return false;
    LightAssignment a;
    a.blob_of_light.assign(M, -1);
    a.cam_from_station = r.cam_from_station;
    a.matched = static_cast<int>(pairs.size());
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      a.blob_of_light[pairs[i].first] = views[pairs[i].second].index;
      a.chi2 += r.residuals_px[i].squaredNorm() /
                gate_variance(pairs[i].second, P[i], r.cam_from_station);
      sum_sq += r.residuals_px[i].squaredNorm();
    }
    a.dof = 2 * a.matched - 6;
    a.rms_px = r.rms_px;
    a.prior_cost = o.attitude_prior ? std::max(0.0, 2.0 * r.cost - sum_sq) /
                                          (prior_sigma_px * prior_sigma_px)
                                    : 0.0;
    if (colour_cue || size_cue) {
      // Within-class scatter of the blobs' features about their class mean:
      // it asks only that lights of one colour (size) look alike and unlike
      // the others, never what colour water leaves of a light, which depends
      // on the water and the range.
      std::map<int, std::pair<Eigen::Vector2d, int>> colour_sum;
      std::map<double, std::pair<double, int>> size_sum;
      for (const auto& [l, v] : pairs) {
        auto& c = colour_sum.try_emplace(colour_class_[l], Eigen::Vector2d::Zero(), 0)
                      .first->second;
        c.first += views[v].colour_feature;
        ++c.second;
        auto& z =
            size_sum.try_emplace(layout_.landmarks[l].diameter_mm, 0.0, 0).first->second;
        z.first += views[v].size_feature;
        ++z.second;
      }
      for (const auto& [l, v] : pairs) {
        if (colour_cue) {
          const auto& c = colour_sum[colour_class_[l]];
          a.cue_cost += (views[v].colour_feature - c.first / c.second).squaredNorm() /
                        (o.colour_sigma * o.colour_sigma);
        }
        if (size_cue) {
          const auto& z = size_sum[layout_.landmarks[l].diameter_mm];
          const double e = views[v].size_feature - z.first / z.second;
          a.cue_cost += e * e / (o.size_sigma * o.size_sigma);
        }
      }
    }
    a.score = a.chi2 + a.cue_cost + a.prior_cost;
    *out = a;
    const bool passes = a.dof > 0 && a.chi2 <= ChiSquareQuantile(a.dof, o.gate_sigmas);
    if (!passes && a.dof > 0 && lit_side(a.cam_from_station) &&
        (!best_failing || a.matched > best_failing->matched ||
         (a.matched == best_failing->matched && a.chi2 < best_failing->chi2)))
      best_failing = a;
    return passes;
  };

  // Nearest free view within the gate for each landmark not yet paired.
  auto add_by_reprojection = [&](const Rigid3d& pose,
                                 std::vector<std::pair<int, int>>* pairs, double gate) {
    std::vector<bool> light_used(M, false), view_used(N, false);
    for (const auto& [l, v] : *pairs) {
      light_used[l] = true;
      view_used[v] = true;
    }
    struct Candidate {
      double d;
      int l, v;
    };
    std::vector<Candidate> cands;
    for (int l = 0; l < M; ++l) {
      if (light_used[l]) continue;
      const Eigen::Vector3d in_camera =
          pose * layout_.landmarks[l].position_in_station_mm;
      const auto p = Project(camera_, in_camera);
      if (!p) continue;
      // A stated layout error moves the light's prediction too: widen the
      // gate by as many of its pixel sigmas as the assignment gate allows.
      double light_gate = gate;
      if (o.layout_sigma_mm > 0.0) {
        const double layout_px = o.gate_sigmas * layout_error_px(in_camera.z());
        light_gate = std::sqrt(gate * gate + layout_px * layout_px);
      }
      for (int v = 0; v < N; ++v) {
        if (view_used[v]) continue;
        const double d = (views[v].pixel - *p).norm();
        if (d <= light_gate) cands.push_back({d, l, v});
      }
    }
    std::sort(cands.begin(), cands.end(),
              [](const Candidate& a, const Candidate& b) { return a.d < b.d; });
    for (const auto& c : cands) {
      if (light_used[c.l] || view_used[c.v]) continue;
      light_used[c.l] = view_used[c.v] = true;
      pairs->push_back({c.l, c.v});
    }
  };

  std::vector<LightAssignment> passing;
  std::set<std::vector<int>> seen;
  bool truncated = false;
  auto evaluate = [&](const std::vector<int>& lights, const std::vector<int>& view_ids) {
    if (result.hypotheses >= o.max_hypotheses) {
      truncated = true;
      return false;
    }
    ++result.hypotheses;
    std::vector<Eigen::Vector3d> P;
    std::vector<Eigen::Vector2d> px;
    for (std::size_t i = 0; i < lights.size(); ++i) {
      P.push_back(layout_.landmarks[lights[i]].position_in_station_mm);
      px.push_back(views[view_ids[i]].pixel);
    }
    const PoseEstimate e = EstimatePose(camera_, P, px, eo);
    if (!e.ok()) return true;
    const PoseCandidateResult* chosen = nullptr;
    for (const auto& c : e.candidates)
      if (lit_side(c.cam_from_station)) {
        chosen = &c;
        break;
      }
    if (!chosen) {
      // Consistent only from behind: what a reflection of the station does.
      double chi2 = 0.0;
      for (std::size_t i = 0; i < view_ids.size(); ++i)
        chi2 += e.best().residuals_px[i].squaredNorm() /
                gate_variance(view_ids[i], P[i], e.best().cam_from_station);
      const int dof = 2 * static_cast<int>(view_ids.size()) - 6;
      if (dof > 0 && chi2 <= ChiSquareQuantile(dof, o.gate_sigmas))
        for (int v : view_ids) reflection[v] = true;
      return true;
    }
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t i = 0; i < lights.size(); ++i)
      pairs.push_back({lights[i], view_ids[i]});
    const std::size_t before = pairs.size();
    add_by_reprojection(chosen->cam_from_station, &pairs, o.reprojection_gate_px);
    LightAssignment a;
    // EstimatePose refined the hypothesis's own pairs already.
    bool pass = score(pairs, chosen->cam_from_station, pairs.size() > before, &a);
    if (!pass && pairs.size() > before) {
      // A blob added by reprojection can be a lamp on top of a light: keep
      // the hypothesis without the additions rather than lose it.
      pairs.resize(before);
      pass = score(pairs, chosen->cam_from_station, false, &a);
    }
    if (pass && lit_side(a.cam_from_station) && seen.insert(a.blob_of_light).second)
      passing.push_back(a);
    return true;
  };

  // Tracking: the predicted pose's reprojection decides the pairs.
  if (predicted) {
    std::vector<std::pair<int, int>> pairs;
    add_by_reprojection(*predicted, &pairs, 3.0 * o.reprojection_gate_px);
    LightAssignment a;
    if (static_cast<int>(pairs.size()) >= o.min_lights &&
        score(pairs, *predicted, true, &a) && lit_side(a.cam_from_station)) {
      // Lights the prediction missed but the refined pose finds.
      std::vector<std::pair<int, int>> more;
      for (int l = 0; l < M; ++l)
        if (a.blob_of_light[l] >= 0)
          for (int v = 0; v < N; ++v)
            if (views[v].index == a.blob_of_light[l]) more.push_back({l, v});
      add_by_reprojection(a.cam_from_station, &more, o.reprojection_gate_px);
      LightAssignment b;
      if (more.size() > pairs.size() && score(more, a.cam_from_station, true, &b)) a = b;
      passing.push_back(a);
      seen.insert(a.blob_of_light);
      result.method = "track";
    }
  }

  if (passing.empty()) {
    const int K = static_cast<int>(ring_.size());
    const RingSets ring_sets = RingCandidateSets(views, K, o);
    if (ring_sets.searched) result.method = "ring";
    const std::vector<std::vector<int>>& subsets = ring_sets.sets;
    // Whether a set of views uses a blob of an assignment that passed.
    auto SharesABlob = [&](const std::vector<int>& subset,
                           const std::vector<LightAssignment>& assignments) {
      std::set<int> used;
      for (const auto& a : assignments) {
        const std::set<int> b = BlobSet(a);
        used.insert(b.begin(), b.end());
      }
      for (int v : subset)
        if (used.count(views[v].index)) return true;
      return false;
    };
    // Every assignment of a set of blobs, in their cyclic order, to the ring
    // that keeps the order: which ring positions are seen, and the rotation.
    auto try_ring_set = [&](const std::vector<int>& set) {
      const int L = static_cast<int>(set.size());
      const std::vector<int> ordered = OrderByAngle(views, set);
      ForEachCombination(K, L, [&](const std::vector<int>& positions) {
        for (int r = 0; r < L; ++r) {
          std::vector<int> lights(L);
          for (int i = 0; i < L; ++i) lights[i] = ring_[positions[(i + r) % L]];
          if (!evaluate(lights, ordered)) return false;
        }
        return true;
      });
    };
    for (const auto& subset : subsets) {
      const int L = static_cast<int>(subset.size());
      if (L < o.min_lights || L > K) continue;
      // A smaller set cannot give an assignment with more lights than one
      // found already (lights off its conic would be on a larger one); it
      // can still be the station below a reflection that kept more lights
      // (prefer_lower_of_two_images), so those keep being searched, but only
      // when none of their blobs is used by what passed: the lower image is
      // disjoint from the upper. (Searching every smaller set cost 10x on a
      // frame with a reflection and lamps: docs/bench/lights.md.)
      int best_matched = 0;
      for (const auto& a : passing) best_matched = std::max(best_matched, a.matched);
      if (L + (M - K) < FewestForTheLowerImage(best_matched, o)) continue;
      if (L + (M - K) < best_matched && SharesABlob(subset, passing)) continue;
      try_ring_set(subset);
      if (truncated) break;
    }
    // A lamp on top of a light moves its centroid but can stay on the
    // ring's conic: retry each set without one of its blobs. When something
    // passed already, only the sets on blobs none of it uses: the station
    // below a reflection that passed on all its lights can be such a set.
    const bool retry_every_set = passing.empty();
    if ((retry_every_set || o.prefer_lower_of_two_images) && !truncated) {
      std::set<std::vector<int>> retried;
      for (const auto& subset : subsets) {
        if (static_cast<int>(subset.size()) <= o.min_lights ||
            static_cast<int>(subset.size()) > K)
          continue;
        if (!retry_every_set && SharesABlob(subset, passing)) continue;
        for (std::size_t drop = 0; drop < subset.size() && !truncated; ++drop) {
          std::vector<int> smaller = subset;
          smaller.erase(smaller.begin() + static_cast<std::ptrdiff_t>(drop));
          std::sort(smaller.begin(), smaller.end());
          if (!retried.insert(smaller).second) continue;
          try_ring_set(smaller);
        }
      }
    }
    if (K < 4) {
      result.method = "exhaustive";
      if (N == M && M <= 7) {
        std::vector<int> perm(N);
        std::iota(perm.begin(), perm.end(), 0);
        std::vector<int> lights(M);
        std::iota(lights.begin(), lights.end(), 0);
        do {
          if (!evaluate(lights, perm)) break;
        } while (std::next_permutation(perm.begin(), perm.end()));
      } else {
        result.status = MatchStatus::kNoConsistentAssignment;
        result.message =
            "the layout has no ring of 4 or more coplanar lights in convex position, and "
            "an exhaustive search needs as many blobs as lights (at most 7)";
        return result;
      }
    }
  }

  if (passing.empty()) {
    result.status = MatchStatus::kNoConsistentAssignment;
    result.message = "no assignment of " + std::to_string(N) +
                     " blob(s) to the layout passes the gate (" +
                     std::to_string(result.hypotheses) + " hypotheses" +
                     (truncated ? ", search truncated" : "") + ")";
    // Every light matched with residuals of a few px, evenly spread: the
    // signature of a layout or intrinsics error, not of a wrong assignment
    // (which leaves some lights pixels off and others far off).
    if (best_failing && best_failing->matched >= std::min(M, N) &&
        best_failing->matched >= 6 && best_failing->rms_px < o.reprojection_gate_px) {
      std::ostringstream hint;
      hint.precision(3);
      hint << "; the best assignment matches " << best_failing->matched << " of " << M
           << " lights at RMS " << best_failing->rms_px
           << " px against a median gate sigma of " << prior_sigma_px
           << " px: residuals that even point at the layout or the intrinsics, not the "
              "assignment (if the layout "
              "is known to a few cm only, say so: layout sigma, dockbench pose "
              "--layout-sigma)";
      result.message += hint.str();
    }
    result.unmatched = unusable;
    for (int v = 0; v < N; ++v)
      result.unmatched.push_back(
          {views[v].index, reflection[v] ? "reflection: fits the layout only from behind"
                                         : "not explained by the layout"});
    return result;
  }
  std::sort(passing.begin(), passing.end(),
            [](const LightAssignment& a, const LightAssignment& b) {
              if (a.matched != b.matched) return a.matched > b.matched;
              return a.score < b.score;
            });
  std::vector<bool> is_reflection_blob(blobs.size(), false);
  result.best = ChooseLowerImage(passing, o, &is_reflection_blob);
  result.alternatives = Alternatives(passing, result.best, o);
  result.status =
      result.alternatives.empty() ? MatchStatus::kOk : MatchStatus::kAmbiguous;
  if (predicted && result.status == MatchStatus::kAmbiguous)
    ContinuityDecides(*predicted, &result);
  if (truncated) result.message = "search truncated at max_hypotheses";
  const std::vector<bool> used =
      FinishPose(camera_, layout_, blobs, views, eo.refine_options, &result);

  result.unmatched = unusable;
  for (int v = 0; v < N; ++v)
    if (!used[views[v].index])
      result.unmatched.push_back(
          {views[v].index, reflection[v] ? "reflection: fits the layout only from behind"
                           : is_reflection_blob[views[v].index]
                               ? "reflection: a second image of the station above it"
                               : "not explained by the layout"});
  return result;
}

}  // namespace dockbench::lights
