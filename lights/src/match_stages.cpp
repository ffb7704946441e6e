#include "match_stages.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <random>

#include "conic.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/flat_port.h"

namespace dockbench::lights::match_stages {

Eigen::Vector2d ColourFeature(const Eigen::Vector3d& bgr) {
  // Channels below 5 % of the strongest carry noise, not colour: clip there
  // so a dark channel does not dominate the log ratios.
  const double floor = std::max(0.05 * bgr.maxCoeff(), 1e-9);
  const double b = std::max(bgr[0], floor), g = std::max(bgr[1], floor),
               r = std::max(bgr[2], floor);
  return {std::log(g / b), std::log(r / b)};
}

long long Binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  long long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

std::vector<int> OrderByAngle(const std::vector<BlobView>& views,
                              std::vector<int> members) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int m : members) mean += views[m].ideal;
  mean /= static_cast<double>(members.size());
  std::sort(members.begin(), members.end(), [&](int a, int b) {
    const Eigen::Vector2d da = views[a].ideal - mean, db = views[b].ideal - mean;
    return std::atan2(da.y(), da.x()) < std::atan2(db.y(), db.x());
  });
  return members;
}

bool ConvexPosition(const std::vector<BlobView>& views, const std::vector<int>& members) {
  std::vector<cv::Point2f> pts;
  for (int m : members)
    pts.emplace_back(static_cast<float>(views[m].ideal.x()),
                     static_cast<float>(views[m].ideal.y()));
  std::vector<int> hull;
  cv::convexHull(pts, hull);
  return hull.size() == members.size();
}

int FewestForTheLowerImage(int most, const MatchOptions& o) {
  if (!o.prefer_lower_of_two_images) return most;
  return std::max(o.min_lights, most - std::max(1, most / 4));
}

std::set<int> BlobSet(const LightAssignment& a) {
  std::set<int> s;
  for (int b : a.blob_of_light)
    if (b >= 0) s.insert(b);
  return s;
}

bool Disjoint(const LightAssignment& a, const LightAssignment& b) {
  const auto sa = BlobSet(a);
  for (int x : BlobSet(b))
    if (sa.count(x)) return false;
  return true;
}

UsableViews MakeUsableViews(const CameraModel& camera, const std::vector<Blob>& blobs,
                            const MatchOptions& o) {
  UsableViews usable;
  std::vector<BlobView>& views = usable.views;
  std::vector<UnmatchedBlob>& unusable = usable.unusable;
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    if (static_cast<int>(views.size()) >= o.max_blobs) {
      unusable.push_back({static_cast<int>(i), "beyond the brightest max_blobs"});
      continue;
    }
    const Blob& b = blobs[i];
    if (!b.centroid_px.allFinite()) {
      unusable.push_back({static_cast<int>(i), "non-finite centroid"});
      continue;
    }
    if (!camera.InImage(b.centroid_px)) {  // no detector gives one; a caller's list might
      unusable.push_back({static_cast<int>(i), "outside the image"});
      continue;
    }
    // The direction of the blob's ray (in the water behind a flat port): a
    // ring's image is a conic in these ideal pixels.
    const PortRay ray = BackProjectWaterRay(camera, b.centroid_px);
    if (!ray.ok() || !(ray.direction.z() > 0.0)) {
      unusable.push_back(
          {static_cast<int>(i), "outside the camera model's valid region"});
      continue;
    }
    BlobView v;
    v.index = static_cast<int>(i);
    v.pixel = b.centroid_px;
    v.ideal = Eigen::Vector2d(
        camera.fx_px * ray.direction.x() / ray.direction.z() + camera.cx_px,
        camera.fy_px * ray.direction.y() / ray.direction.z() + camera.cy_px);
    v.sigma = std::max(o.sigma_floor_px, o.centroid_sigma_px > 0.0 ? o.centroid_sigma_px
                                                                   : b.centroid_sigma_px);
    v.gate_sigma = std::max(v.sigma, o.gate_sigma_floor_px);
    v.colour_feature = ColourFeature(b.colour_bgr);
    v.size_feature = 0.5 * std::log(std::max(1, b.area_px));
    views.push_back(v);
  }
  return usable;
}

RingSets RingCandidateSets(const std::vector<BlobView>& views, int ring_size,
                           const MatchOptions& o) {
  RingSets out;
  std::vector<std::vector<int>>& subsets = out.sets;
  bool& searched = out.searched;
  const int K = ring_size;
  const int N = static_cast<int>(views.size());
  if (K >= 5 && N >= 5) {
    searched = true;
    std::map<std::uint64_t, int> masks;
    auto try_five = [&](const std::vector<int>& c) {
      const Eigen::Vector2d* pts[5];
      for (int i = 0; i < 5; ++i) pts[i] = &views[c[i]].ideal;
      const auto conic = internal::ConicThrough(pts);
      if (!conic || !conic->IsEllipse()) return;
      std::uint64_t mask = 0;
      int count = 0;
      for (int v = 0; v < N; ++v)
        if (conic->SampsonDistance(views[v].ideal) <= o.conic_tolerance_px) {
          mask |= Bit(v);
          ++count;
        }
      if (count >= 5) masks[mask] = count;
    };
    if (Binomial(N, 5) <= 20000) {
      ForEachCombination(N, 5, [&](const std::vector<int>& c) {
        try_five(c);
        return true;
      });
    } else {
      std::mt19937_64 rng(
          0x636f6e6963ULL);  // fixed: the same frame gives the same result
      std::vector<int> idx(N);
      std::iota(idx.begin(), idx.end(), 0);
      for (int s = 0; s < 20000; ++s) {
        for (int i = 0; i < 5; ++i) std::swap(idx[i], idx[i + rng() % (N - i)]);
        std::vector<int> c(idx.begin(), idx.begin() + 5);
        try_five(c);
      }
    }
    std::vector<std::pair<int, std::uint64_t>> ranked;
    for (const auto& [mask, count] : masks) ranked.push_back({count, mask});
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    std::vector<std::uint64_t> taken;
    for (const auto& [count, mask] : ranked) {
      if (taken.size() >= 16) break;
      bool covered = false;
      for (auto t : taken) covered = covered || ((mask & t) == mask);
      if (covered) continue;
      taken.push_back(mask);
      std::vector<int> members;
      for (int v = 0; v < N; ++v)
        if (mask & Bit(v)) members.push_back(v);
      if (count <= K) {
        subsets.push_back(members);
      } else if (Binomial(count, K) <= 256) {
        ForEachCombination(count, K, [&](const std::vector<int>& c) {
          std::vector<int> s;
          for (int i : c) s.push_back(members[i]);
          subsets.push_back(s);
          return true;
        });
      }
    }
  }
  if (subsets.empty() && K >= 4 && (K == 4 || N <= 6)) {
    searched = true;
    const int n = std::min(N, 12);
    ForEachCombination(n, 4, [&](const std::vector<int>& c) {
      if (ConvexPosition(views, c)) subsets.push_back(c);
      return true;
    });
  }
  std::stable_sort(subsets.begin(), subsets.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

LightAssignment ChooseLowerImage(const std::vector<LightAssignment>& passing,
                                 const MatchOptions& o,
                                 std::vector<bool>* is_reflection_blob) {
  LightAssignment best = passing.front();
  if (o.prefer_lower_of_two_images) {
    Eigen::Vector3d down_cam = Eigen::Vector3d::UnitY();
    if (o.attitude_prior) {
      // The station's own down (its +y, the optical mounting) in the camera
      // frame at the prior's pitch and roll: yaw does not move it out of the
      // vertical plane that matters here.
      YawPitchRollDeg ypr{0.0, o.attitude_prior->pitch_deg, o.attitude_prior->roll_deg};
      down_cam = RotationFromYawPitchRoll(ypr) * Eigen::Vector3d::UnitY();
    }
    const int fewest = FewestForTheLowerImage(best.matched, o);
    for (const auto& a : passing) {
      if (a.matched < fewest || !Disjoint(a, best)) continue;
      const auto lower = [&](const LightAssignment& x) {
        return x.cam_from_station.translation.dot(down_cam) /
               x.cam_from_station.translation.norm();
      };
      LightAssignment upper = a;
      if (lower(a) > lower(best)) {
        upper = best;
        best = a;
      }
      for (int b : BlobSet(upper)) (*is_reflection_blob)[b] = true;
    }
  }
  return best;
}

std::vector<LightAssignment> Alternatives(const std::vector<LightAssignment>& passing,
                                          const LightAssignment& best,
                                          const MatchOptions& o) {
  std::vector<LightAssignment> out;
  for (const auto& a : passing)
    if (a.blob_of_light != best.blob_of_light && a.matched == best.matched &&
        !Disjoint(a, best) && a.score <= best.score + o.ambiguity_chi2)
      out.push_back(a);
  return out;
}

void ContinuityDecides(const Rigid3d& predicted, MatchResult* result) {
  // Continuity decides between symmetric assignments when exactly one is
  // near the prediction.
  std::vector<LightAssignment> all = {result->best};
  all.insert(all.end(), result->alternatives.begin(), result->alternatives.end());
  int near = -1, count_near = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (RotationDistanceRad(all[i].cam_from_station.rotation, predicted.rotation) <
        10.0 * M_PI / 180.0) {
      near = static_cast<int>(i);
      ++count_near;
    }
  if (count_near == 1) {
    result->best = all[near];
    result->alternatives.clear();
    result->status = MatchStatus::kOk;
    result->method += "+track";
  }
}

std::vector<bool> FinishPose(const CameraModel& camera, const Layout& layout,
                             const std::vector<Blob>& blobs,
                             const std::vector<BlobView>& views,
                             const RefineOptions& refine_options,
                             const std::vector<double>& weight_of_light,
                             double layout_sigma_mm, MatchResult* result) {
  const int M = static_cast<int>(layout.landmarks.size());
  // The final pose and its covariance, with the matched centroids' sigma.
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector2d> px;
  std::vector<double> weights, sigmas;
  double sum_s2 = 0.0;
  std::vector<bool> used(blobs.size(), false);
  for (int l = 0; l < M; ++l) {
    const int b = result->best.blob_of_light[l];
    if (b < 0) continue;
    used[b] = true;
    P.push_back(layout.landmarks[l].position_in_station_mm);
    px.push_back(blobs[b].centroid_px);
    weights.push_back(weight_of_light[l]);
    double sigma = 0.0;  // every matched blob has its view
    for (const auto& v : views)
      if (v.index == b) sigma = v.sigma;
    sigmas.push_back(sigma);
    sum_s2 += sigma * sigma;
  }
  result->pixel_sigma_px = std::sqrt(sum_s2 / static_cast<double>(P.size()));
  PoseEstimate& e = result->estimate;
  const RefineResult r =
      EvaluatePose(camera, P, px, result->best.cam_from_station, refine_options, weights);
  e.status = PoseStatus::kOk;
  PoseCandidateResult c;
  c.cam_from_station = result->best.cam_from_station;
  c.cost = r.cost;
  c.rms_px = r.rms_px;
  c.residuals_px = r.residuals_px;
  c.origin = result->method;
  e.candidates.push_back(c);
  // The planar ambiguity's other minimum, for the ratio the pose tools report.
  const LayoutPlane plane = FitLayoutPlane(P, 1.0);
  if (plane.planar) {
    const Rigid3d flip =
        MirrorAboutLineOfSight(c.cam_from_station, plane.centroid_mm, plane.normal);
    const RefineResult f = RefinePose(camera, P, px, flip, refine_options, weights);
    if (f.usable && RotationDistanceRad(f.cam_from_station.rotation,
                                        c.cam_from_station.rotation) > 1e-3) {
      PoseCandidateResult second;
      second.cam_from_station = f.cam_from_station;
      second.cost = f.cost;
      second.rms_px = f.rms_px;
      second.residuals_px = f.residuals_px;
      second.origin = "refined-flip";
      e.candidates.push_back(second);
    }
  }
  e.second_to_best_cost_ratio = e.candidates.size() > 1 && c.cost > 0.0
                                    ? e.candidates[1].cost / c.cost
                                    : std::numeric_limits<double>::infinity();
  // Each light by its own sigma, through the weights the refinement used: a
  // core a rim cut to 2 px beside lights known to 0.2 px does not make them
  // all 2 px (one sigma for all, their RMS, did).
  e.covariance = ComputeWeightedPoseCovariance(camera, P, c.cam_from_station, sigmas,
                                               weights, refine_options, layout_sigma_mm);
  return used;
}

}  // namespace dockbench::lights::match_stages
