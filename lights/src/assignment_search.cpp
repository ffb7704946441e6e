#include "assignment_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "dockbench/pose/chi_square.h"
#include "dockbench/pose/refine.h"
#include "dockbench/pose/solver_tolerances.h"
#include "median.h"

namespace dockbench::lights::match_stages {

AssignmentSearch::AssignmentSearch(const CameraModel& camera, const Layout& layout,
                                   const MatchOptions& o, const LayoutCues& cues,
                                   bool colour_image, const std::vector<BlobView>& views)
    : camera_(camera),
      layout_(layout),
      o_(o),
      cues_(cues),
      views_(views),
      colour_cue_(o.use_colour && colour_image && cues.colour_cue),
      size_cue_(o.use_size && cues.size_cue),
      focal_px_(std::sqrt(camera.fx_px * camera.fy_px)),
      reflection_(views.size(), false) {
  // The assignment gate (chi2 with the centroid sigmas) decides, not the
  // estimator's own consistency gate.
  estimator_options_.consistency_gate_sigmas = 0.0;
  estimator_options_.compute_covariance = false;
  estimator_options_.refine_options.attitude_prior = o.attitude_prior;
  // The prior weighs like one centroid: its residual is in that sigma.
  std::vector<double> sigmas;
  for (const auto& v : views) sigmas.push_back(v.gate_sigma);
  prior_sigma_px_ = internal::UpperMedian(&sigmas);
  estimator_options_.refine_options.prior_pixel_sigma_px = prior_sigma_px_;
  refine_options_ = estimator_options_.refine_options;
  RefineOptions& screening = estimator_options_.refine_options;
  screening.attitude_prior.reset();
  screening.screening_relative_cost = kHypothesisScreening.relative_cost;
  screening.max_iterations = kHypothesisScreening.max_iterations;
  screening.max_passes = kHypothesisScreening.max_passes;
}

double AssignmentSearch::LayoutErrorPx(double depth_mm) const {
  return focal_px_ * o_.layout_sigma_mm / std::max(depth_mm, 1.0);
}

double AssignmentSearch::GateVariance(int view, const Eigen::Vector3d& p_station,
                                      const Rigid3d& pose) const {
  const double s = views_[view].gate_sigma;
  if (!(o_.layout_sigma_mm > 0.0)) return s * s;
  const double l = LayoutErrorPx((pose * p_station).z());
  return s * s + l * l;
}

bool AssignmentSearch::LitSide(const Rigid3d& cam_from_station) const {
  if (!o_.require_lit_side) return true;
  const Eigen::Vector3d camera_in_station = cam_from_station.Inverse().translation;
  return (camera_in_station - cues_.ring_centroid).dot(cues_.ring_normal) < 0.0;
}

bool AssignmentSearch::Score(const std::vector<LightViewPair>& pairs,
                             const Rigid3d& start, ScoreMode mode, LightAssignment* out) {
  const int M = static_cast<int>(layout_.landmarks.size());
  const bool refine = mode != ScoreMode::kEvaluate;
  const RefineOptions& ro =
      mode == ScoreMode::kScreen ? estimator_options_.refine_options : refine_options_;
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector2d> px;
  P.reserve(pairs.size());
  px.reserve(pairs.size());
  for (const auto& [l, v] : pairs) {
    P.push_back(layout_.landmarks[l].position_in_station_mm);
    px.push_back(views_[v].pixel);
  }
  std::vector<double> weights;
  weights.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    weights.push_back(Weight(pairs[i].second, P[i], start));
  // An evaluation takes the prior in, whatever a screening refinement left out.
  const RefineResult r =
      refine ? RefinePose(camera_, P, px, start, ro, weights)
             : EvaluatePose(camera_, P, px, start, refine_options_, weights);
  if (!r.usable) return false;
  LightAssignment a;
  a.blob_of_light.assign(M, -1);
  a.cam_from_station = r.cam_from_station;
  a.matched = static_cast<int>(pairs.size());
  double weighted_sum_sq = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    a.blob_of_light[pairs[i].first] = views_[pairs[i].second].index;
    a.chi2 += r.residuals_px[i].squaredNorm() /
              GateVariance(pairs[i].second, P[i], r.cam_from_station);
    weighted_sum_sq += weights[i] * weights[i] * r.residuals_px[i].squaredNorm();
  }
  a.dof = 2 * a.matched - 6;
  a.rms_px = r.rms_px;
  if (o_.attitude_prior) {
    // The screening refinement leaves the prior out: its cost at the pose.
    const double cost =
        mode == ScoreMode::kScreen
            ? EvaluatePose(camera_, P, px, r.cam_from_station, refine_options_, weights)
                  .cost
            : r.cost;
    a.prior_cost =
        std::max(0.0, 2.0 * cost - weighted_sum_sq) / (prior_sigma_px_ * prior_sigma_px_);
  }
  if (colour_cue_ || size_cue_) {
    // Within-class scatter of the blobs' features about their class mean: it
    // asks only that lights of one colour (size) look alike and unlike the
    // others, never what colour water leaves of a light, which depends on the
    // water and the range.
    std::map<int, std::pair<Eigen::Vector2d, int>> colour_sum;
    std::map<double, std::pair<double, int>> size_sum;
    for (const auto& [l, v] : pairs) {
      auto& c = colour_sum.try_emplace(cues_.colour_class[l], Eigen::Vector2d::Zero(), 0)
                    .first->second;
      c.first += views_[v].colour_feature;
      ++c.second;
      auto& z =
          size_sum.try_emplace(layout_.landmarks[l].diameter_mm, 0.0, 0).first->second;
      z.first += views_[v].size_feature;
      ++z.second;
    }
    for (const auto& [l, v] : pairs) {
      if (colour_cue_) {
        const auto& c = colour_sum[cues_.colour_class[l]];
        a.cue_cost += (views_[v].colour_feature - c.first / c.second).squaredNorm() /
                      (o_.colour_sigma * o_.colour_sigma);
      }
      if (size_cue_) {
        const auto& z = size_sum[layout_.landmarks[l].diameter_mm];
        const double e = views_[v].size_feature - z.first / z.second;
        a.cue_cost += e * e / (o_.size_sigma * o_.size_sigma);
      }
    }
  }
  a.score = a.chi2 + a.cue_cost + a.prior_cost;
  *out = a;
  const bool passes = a.dof > 0 && a.chi2 <= ChiSquareQuantile(a.dof, o_.gate_sigmas);
  if (!passes && a.dof > 0 && LitSide(a.cam_from_station) &&
      (!best_failing_ || a.matched > best_failing_->matched ||
       (a.matched == best_failing_->matched && a.chi2 < best_failing_->chi2)))
    best_failing_ = a;
  return passes;
}

void AssignmentSearch::AddByReprojection(const Rigid3d& pose,
                                         std::vector<LightViewPair>* pairs,
                                         double gate_px) const {
  const int M = static_cast<int>(layout_.landmarks.size());
  const int N = static_cast<int>(views_.size());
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
    const Eigen::Vector3d in_camera = pose * layout_.landmarks[l].position_in_station_mm;
    const auto p = Project(camera_, in_camera);
    if (!p) continue;
    // A stated layout error moves the light's prediction too: widen the gate
    // by as many of its pixel sigmas as the assignment gate allows.
    double light_gate = gate_px;
    if (o_.layout_sigma_mm > 0.0) {
      const double layout_px = o_.gate_sigmas * LayoutErrorPx(in_camera.z());
      light_gate = std::sqrt(gate_px * gate_px + layout_px * layout_px);
    }
    for (int v = 0; v < N; ++v) {
      if (view_used[v]) continue;
      const double d = (views_[v].pixel - *p).norm();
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
}

std::vector<LightViewPair> AssignmentSearch::PairsOf(const LightAssignment& a) const {
  std::vector<LightViewPair> pairs;
  for (int l = 0; l < static_cast<int>(a.blob_of_light.size()); ++l)
    if (a.blob_of_light[l] >= 0)
      for (int v = 0; v < static_cast<int>(views_.size()); ++v)
        if (views_[v].index == a.blob_of_light[l]) pairs.push_back({l, v});
  return pairs;
}

std::vector<double> AssignmentSearch::WeightsOfLights(const LightAssignment& a) const {
  std::vector<double> weights(a.blob_of_light.size(), 1.0);
  for (const auto& [l, v] : PairsOf(a))
    weights[l] =
        Weight(v, layout_.landmarks[l].position_in_station_mm, a.cam_from_station);
  return weights;
}

void AssignmentSearch::PolishPassing() {
  std::vector<LightAssignment> screened;
  screened.swap(passing_);
  passing_blobs_.clear();
  for (const auto& a : screened) {
    LightAssignment polished;
    if (Score(PairsOf(a), a.cam_from_station, ScoreMode::kRefine, &polished) &&
        LitSide(polished.cam_from_station))
      AddPassing(polished);
  }
}

void AssignmentSearch::AddPassing(const LightAssignment& a) {
  passing_.push_back(a);
  const std::set<int> blobs = BlobSet(a);
  passing_blobs_.insert(blobs.begin(), blobs.end());
}

bool AssignmentSearch::SharesAPassingBlob(const std::vector<int>& set) const {
  for (int v : set)
    if (passing_blobs_.count(views_[v].index)) return true;
  return false;
}

const Rigid3d* AssignmentSearch::LeastCostLitSide(
    const std::vector<Rigid3d>& poses, const std::vector<Eigen::Vector3d>& P,
    const std::vector<Eigen::Vector2d>& px) const {
  const Rigid3d* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& pose : poses) {
    if (!LitSide(pose)) continue;
    if (!o_.attitude_prior) return &pose;  // the minima come in order of cost
    const RefineResult r = EvaluatePose(camera_, P, px, pose, refine_options_);
    if (r.usable && r.cost < best_cost) {
      best_cost = r.cost;
      best = &pose;
    }
  }
  return best;
}

std::vector<Rigid3d> AssignmentSearch::Minima(const std::vector<int>& lights,
                                              const std::vector<Eigen::Vector3d>& P,
                                              const std::vector<Eigen::Vector2d>& px) {
  const auto pose_it = [&] {
    std::vector<Rigid3d> out;
    const PoseEstimate e = EstimatePose(camera_, P, px, estimator_options_);
    if (e.ok())
      for (const auto& c : e.candidates) out.push_back(c.cam_from_station);
    return out;
  };
  if (!share_minima_ || cues_.rotations.empty()) return pose_it();
  // The family's least member, key = rotation via applied to lights.
  std::vector<int> key = lights;
  const LayoutRotation* via = nullptr;
  for (const auto& rot : cues_.rotations) {
    std::vector<int> image(lights.size());
    for (std::size_t i = 0; i < lights.size(); ++i) image[i] = rot.permutation[lights[i]];
    if (image < key) {
      key = std::move(image);
      via = &rot;
    }
  }
  // Light l at p seen where the key's light at c + S (p - c) is: a pose
  // (R, t) of this hypothesis is (R S^T, t + (R - R S^T) c) of the key's,
  // and back with S for S^T.
  const auto turn = [&](const Rigid3d& x, const Eigen::Matrix3d& M) {
    Rigid3d y = x;
    if (via) {
      y.rotation = x.rotation * M;
      y.translation = x.translation + (x.rotation - y.rotation) * via->centroid_mm;
    }
    return y;
  };
  const Eigen::Matrix3d S = via ? via->rotation : Eigen::Matrix3d::Identity();
  const auto found = family_minima_.find(key);
  if (found != family_minima_.end()) {
    std::vector<Rigid3d> out;
    for (const auto& y : found->second) out.push_back(turn(y, S));
    return out;
  }
  std::vector<Rigid3d> mine = pose_it();
  std::vector<Rigid3d>& keyed = family_minima_[key];
  for (const auto& x : mine) keyed.push_back(turn(x, S.transpose()));
  return mine;
}

bool AssignmentSearch::Evaluate(const std::vector<int>& lights,
                                const std::vector<int>& view_ids) {
  if (hypotheses_ >= o_.max_hypotheses) {
    truncated_ = true;
    return false;
  }
  ++hypotheses_;
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector2d> px;
  P.reserve(lights.size());
  px.reserve(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) {
    P.push_back(layout_.landmarks[lights[i]].position_in_station_mm);
    px.push_back(views_[view_ids[i]].pixel);
  }
  const std::vector<Rigid3d> minima = Minima(lights, P, px);
  if (minima.empty()) return true;
  const Rigid3d* chosen = LeastCostLitSide(minima, P, px);
  if (!chosen) {
    // Consistent only from behind: what a reflection of the station does.
    const RefineResult r =
        EvaluatePose(camera_, P, px, minima.front(), estimator_options_.refine_options);
    if (!r.usable) return true;
    double chi2 = 0.0;
    for (std::size_t i = 0; i < view_ids.size(); ++i)
      chi2 += r.residuals_px[i].squaredNorm() /
              GateVariance(view_ids[i], P[i], minima.front());
    const int dof = 2 * static_cast<int>(view_ids.size()) - 6;
    if (dof > 0 && chi2 <= ChiSquareQuantile(dof, o_.gate_sigmas))
      for (int v : view_ids) reflection_[v] = true;
    return true;
  }
  std::vector<LightViewPair> pairs;
  pairs.reserve(layout_.landmarks.size());  // room for the additions too
  for (std::size_t i = 0; i < lights.size(); ++i)
    pairs.push_back({lights[i], view_ids[i]});
  const std::size_t before = pairs.size();
  AddByReprojection(*chosen, &pairs, o_.reprojection_gate_px);
  LightAssignment a;
  // The minima are the hypothesis's own pairs refined already.
  bool pass =
      Score(pairs, *chosen,
            pairs.size() > before ? ScoreMode::kScreen : ScoreMode::kEvaluate, &a);
  if (!pass && pairs.size() > before) {
    // A blob added by reprojection can be a lamp on top of a light: keep the
    // hypothesis without the additions rather than lose it.
    pairs.resize(before);
    pass = Score(pairs, *chosen, ScoreMode::kEvaluate, &a);
  }
  if (pass && LitSide(a.cam_from_station) && seen_.insert(a.blob_of_light).second)
    AddPassing(a);
  return true;
}

bool AssignmentSearch::Track(const Rigid3d& predicted) {
  std::vector<LightViewPair> pairs;
  AddByReprojection(predicted, &pairs, 3.0 * o_.reprojection_gate_px);
  LightAssignment a;
  if (static_cast<int>(pairs.size()) < o_.min_lights ||
      !Score(pairs, predicted, ScoreMode::kRefine, &a) || !LitSide(a.cam_from_station))
    return false;
  // Lights the prediction missed but the refined pose finds.
  std::vector<LightViewPair> more = PairsOf(a);
  AddByReprojection(a.cam_from_station, &more, o_.reprojection_gate_px);
  LightAssignment b;
  if (more.size() > pairs.size() &&
      Score(more, a.cam_from_station, ScoreMode::kRefine, &b))
    a = b;
  AddPassing(a);
  seen_.insert(a.blob_of_light);
  return true;
}

void AssignmentSearch::TryRingSet(const std::vector<int>& set) {
  const int K = static_cast<int>(cues_.ring.size());
  const int L = static_cast<int>(set.size());
  const std::vector<int> ordered = OrderByAngle(views_, set);
  family_minima_.clear();  // they hold for these views only
  share_minima_ = true;
  ForEachCombination(K, L, [&](const std::vector<int>& positions) {
    for (int r = 0; r < L; ++r) {
      std::vector<int> lights(L);
      for (int i = 0; i < L; ++i) lights[i] = cues_.ring[positions[(i + r) % L]];
      if (!Evaluate(lights, ordered)) return false;
    }
    return true;
  });
}

void AssignmentSearch::SearchRing(const RingSets& ring_sets) {
  const int M = static_cast<int>(layout_.landmarks.size());
  const int K = static_cast<int>(cues_.ring.size());
  for (const auto& set : ring_sets.sets) {
    const int L = static_cast<int>(set.size());
    if (L < o_.min_lights || L > K) continue;
    // A smaller set cannot give an assignment with more lights than one
    // found already (lights off its conic would be on a larger one); it can
    // still be the station below a reflection that kept more lights
    // (prefer_lower_of_two_images), so those keep being searched, but only
    // when none of their blobs is used by what passed: the lower image is
    // disjoint from the upper. (Searching every smaller set cost 10x on a
    // frame with a reflection and lamps: docs/bench/lights.md.)
    int best_matched = 0;
    for (const auto& a : passing_) best_matched = std::max(best_matched, a.matched);
    if (L + (M - K) < FewestForTheLowerImage(best_matched, o_)) continue;
    if (L + (M - K) < best_matched && SharesAPassingBlob(set)) continue;
    TryRingSet(set);
    if (truncated_) break;
  }
  // A lamp on top of a light moves its centroid but can stay on the ring's
  // conic: retry each set without one of its blobs. When something passed
  // already, only the sets on blobs none of it uses: the station below a
  // reflection that passed on all its lights can be such a set.
  const bool retry_every_set = passing_.empty();
  if (!(retry_every_set || o_.prefer_lower_of_two_images) || truncated_) return;
  std::set<std::vector<int>> retried;
  for (const auto& set : ring_sets.sets) {
    if (static_cast<int>(set.size()) <= o_.min_lights || static_cast<int>(set.size()) > K)
      continue;
    if (!retry_every_set && SharesAPassingBlob(set)) continue;
    for (std::size_t drop = 0; drop < set.size() && !truncated_; ++drop) {
      std::vector<int> smaller = set;
      smaller.erase(smaller.begin() + static_cast<std::ptrdiff_t>(drop));
      std::sort(smaller.begin(), smaller.end());
      if (!retried.insert(smaller).second) continue;
      TryRingSet(smaller);
    }
  }
}

bool AssignmentSearch::SearchExhaustive() {
  const int M = static_cast<int>(layout_.landmarks.size());
  const int N = static_cast<int>(views_.size());
  if (N != M || M > 7) return false;
  share_minima_ = false;
  std::vector<int> perm(N);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<int> lights(M);
  std::iota(lights.begin(), lights.end(), 0);
  do {
    if (!Evaluate(lights, perm)) break;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return true;
}

}  // namespace dockbench::lights::match_stages
