// One start of the design search: darts on the placement, then Ceres on the
// cruise cells' bounds (relative to the start's own, so that every start's
// problem is scaled alike) with the constraints as hinge penalties.
#include <ceres/ceres.h>
#include <ceres/dynamic_numeric_diff_cost_function.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "design_cells.h"
#include "design_placement.h"
#include "dockbench/layout/design.h"
#include "dockbench/pose/symmetry.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench::layout {
namespace {

// A penalty this many times a cell's relative bound per unit of violation,
// times the root of the cells' count (the cells' residuals add up): heavy
// enough that the refinement does not trade a constraint for accuracy.
constexpr double kPenaltyWeight = 10.0;
// The symmetry margin is held at this multiple of the spec's, so that the
// bound's pull towards a regular layout stops short of the constraint.
constexpr double kMarginSlack = 1.2;
// The spacing and keep-out penalties start this much inside the limits, so
// that what a penalty leaves unresolved stays on the legal side.
constexpr double kLimitSlack = 1.02;
// A cell without a bound (fewer than four lights): this many times the
// start's typical cell.
constexpr double kUnposedCell = 10.0;

// The design's free parameters: each light's angle about the station axis,
// its radius when the placement is an annulus, its height on a raised mount.
struct Parameterisation {
  int n = 0;
  bool radii = false, heights = false;
  int size() const { return n * (1 + radii + heights); }
  std::vector<double> From(const std::vector<Eigen::Vector3d>& p) const {
    std::vector<double> x;
    for (const auto& q : p) x.push_back(std::atan2(q.y(), q.x()));
    if (radii)
      for (const auto& q : p) x.push_back(q.head<2>().norm());
    if (heights)
      for (const auto& q : p) x.push_back(-q.z());
    return x;
  }
  void To(const double* x, double fixed_radius_mm, Layout* layout) const {
    for (int i = 0; i < n; ++i) {
      const double r = radii ? x[n + i] : fixed_radius_mm;
      const double h = heights ? x[(radii ? 2 : 1) * n + i] : 0.0;
      layout->landmarks[i].position_in_station_mm =
          Eigen::Vector3d(r * std::cos(x[i]), r * std::sin(x[i]), -h);
    }
  }
};

struct RefinementCost {
  const DesignProblem* problem;
  const std::vector<internal::DesignCells>* cameras;
  Parameterisation param;
  Layout layout;  // ids and colours; positions written per evaluation
  double rotation_ref_deg = 1.0, position_ref_mm = 1.0, margin_target_mm = 0.0;
  double penalty_weight = kPenaltyWeight;
  DesignSpec slack_spec;  // keep-out zones widened by kLimitSlack
  mutable Layout scratch;
  mutable int evaluations = 0;

  int NumResiduals() const {
    const int n = param.n;
    int cells = 0;
    for (const auto& c : *cameras) cells += c.size();
    return 2 * cells + n * (n - 1) / 2 + n + 1;
  }

  bool operator()(double const* const* x, double* r) const {
    ++evaluations;
    scratch = layout;
    param.To(x[0], problem->spec.min_radius_mm, &scratch);
    const DesignSpec& s = problem->spec;
    // Position matters to a vehicle too: a third of the weight when the
    // objective is rotation, and the other way round.
    const bool rot = s.objective == DesignObjective::kRotationP95;
    const double w_rot = rot ? 1.0 : 1.0 / 3.0, w_pos = rot ? 1.0 / 3.0 : 1.0;
    // While the final approach's coverage is short of the spec's, each
    // uncovered final cell pulls lights into its image (a smooth count).
    bool short_of_coverage = false;
    int finals = 0;
    for (const auto& cells : *cameras) finals += cells.final_count();
    if (s.min_final_approach_coverage > 0.0 && finals > 0) {
      int covered = 0;
      for (const auto& cells : *cameras)
        for (int c = 0; c < cells.size(); ++c)
          if (!cells.cruise(c)) covered += cells.Bound(scratch, c).valid;
      short_of_coverage = covered < s.min_final_approach_coverage * finals - 1e-9;
    }
    int k = 0;
    for (const auto& cells : *cameras)
      for (int c = 0; c < cells.size(); ++c) {
        if (!cells.counts(c)) {
          const double soft =
              short_of_coverage ? cells.SoftInView(scratch, c, 20.0) : 4.0;
          r[k++] = penalty_weight * std::max(0.0, 4.0 - soft) / 4.0 /
                   std::sqrt(std::max(1, finals));
          r[k++] = 0.0;
          continue;
        }
        const internal::CellBound b = cells.Bound(scratch, c);
        r[k++] = w_rot * (b.valid ? b.rotation_deg / rotation_ref_deg : kUnposedCell);
        r[k++] = w_pos * (b.valid ? b.position_mm / position_ref_mm : kUnposedCell);
      }
    const auto& L = scratch.landmarks;
    for (int i = 0; i < param.n; ++i)
      for (int j = i + 1; j < param.n; ++j)
        r[k++] =
            penalty_weight *
            std::max(
                0.0,
                kLimitSlack * s.min_spacing_mm -
                    (L[i].position_in_station_mm - L[j].position_in_station_mm).norm()) /
            s.min_spacing_mm;
    for (int i = 0; i < param.n; ++i)
      r[k++] = penalty_weight *
               internal::PlacementViolationMm(slack_spec, L[i].position_in_station_mm) /
               s.min_spacing_mm;
    double margin_penalty = 0.0;
    if (margin_target_mm > 0.0) {
      const double m = NearestRelabeling(scratch, s.colour_is_cue).margin_mm;
      margin_penalty = std::max(0.0, 1.0 - m / margin_target_mm);
    }
    r[k++] = penalty_weight * margin_penalty;
    return true;
  }
};

Layout StartLayout(const DesignProblem& problem, const std::vector<Eigen::Vector3d>& p,
                   std::mt19937_64* rng) {
  const DesignSpec& s = problem.spec;
  Layout layout;
  layout.name =
      (s.name.empty() ? std::string("design") : s.name) + "-" + std::to_string(p.size());
  std::uniform_int_distribution<int> colour(
      0, std::max<int>(0, static_cast<int>(s.colours.size()) - 1));
  for (std::size_t i = 0; i < p.size(); ++i) {
    Landmark l;
    l.id = static_cast<int>(i) + 1;
    l.position_in_station_mm = p[i];
    if (!s.colours.empty()) l.colour = s.colours[s.colour_is_cue ? colour(*rng) : 0];
    l.emission_half_angle_deg = s.emission_half_angle_deg;
    layout.landmarks.push_back(l);
  }
  return layout;
}

}  // namespace

DesignCandidate RunDesignStart(const DesignProblem& problem, int num_lights,
                               int start_index) {
  DesignCandidate c;
  c.num_lights = num_lights;
  c.start_index = start_index;
  const DesignSpec& s = problem.spec;
  std::mt19937_64 rng(DeriveSeed(s.seed, static_cast<std::uint64_t>(num_lights),
                                 static_cast<std::uint64_t>(start_index)));
  std::vector<Eigen::Vector3d> p;
  if (!internal::PlacementSampler(s).Place(num_lights, &rng, &p)) return c;
  c.placed = true;
  c.layout = StartLayout(problem, p, &rng);
  const std::vector<internal::DesignCells> cameras =
      internal::CellsOfEveryCamera(problem);

  RefinementCost* cost = new RefinementCost;
  cost->problem = &problem;
  cost->cameras = &cameras;
  cost->param.n = num_lights;
  cost->param.radii = s.max_radius_mm > s.min_radius_mm;
  cost->param.heights = s.max_height_mm > 0.0;
  cost->layout = c.layout;
  cost->slack_spec = s;
  for (auto& z : cost->slack_spec.keep_out) z.radius_mm *= kLimitSlack;
  // Scales: the start's median finite cell bound.
  std::vector<double> rot, pos;
  int counted = 0;
  for (const auto& cells : cameras)
    for (int k = 0; k < cells.size(); ++k) {
      if (!cells.counts(k)) continue;
      ++counted;
      const internal::CellBound b = cells.Bound(c.layout, k);
      if (b.valid) rot.push_back(b.rotation_deg), pos.push_back(b.position_mm);
    }
  if (!rot.empty()) {
    std::nth_element(rot.begin(), rot.begin() + rot.size() / 2, rot.end());
    std::nth_element(pos.begin(), pos.begin() + pos.size() / 2, pos.end());
    cost->rotation_ref_deg = std::max(1e-9, rot[rot.size() / 2]);
    cost->position_ref_mm = std::max(1e-9, pos[pos.size() / 2]);
  }
  cost->penalty_weight = kPenaltyWeight * std::sqrt(std::max(1, counted));
  cost->margin_target_mm =
      kMarginSlack * s.min_symmetry_margin_sigma * problem.envelope.pixel_sigma_px *
      cameras.front().farthest_mm() / internal::SmallestFocalPx(problem);

  std::vector<double> x = cost->param.From(p);
  if (s.iterations > 0) {
    ceres::NumericDiffOptions diff;
    diff.relative_step_size = 1e-4;
    auto* f = new ceres::DynamicNumericDiffCostFunction<RefinementCost, ceres::CENTRAL>(
        cost, ceres::TAKE_OWNERSHIP, diff);
    f->AddParameterBlock(cost->param.size());
    f->SetNumResiduals(cost->NumResiduals());
    ceres::Problem solve;
    solve.AddResidualBlock(f, nullptr, x.data());
    const int n = num_lights;
    if (cost->param.radii)
      for (int i = 0; i < n; ++i) {
        solve.SetParameterLowerBound(x.data(), n + i, s.min_radius_mm);
        solve.SetParameterUpperBound(x.data(), n + i, s.max_radius_mm);
      }
    if (cost->param.heights) {
      const int h0 = (cost->param.radii ? 2 : 1) * n;
      for (int i = 0; i < n; ++i) {
        solve.SetParameterLowerBound(x.data(), h0 + i, 0.0);
        solve.SetParameterUpperBound(x.data(), h0 + i, s.max_height_mm);
      }
    }
    ceres::Solver::Options options;
    options.max_num_iterations = s.iterations;
    options.linear_solver_type = ceres::DENSE_QR;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &solve, &summary);
    c.evaluations = cost->evaluations;
    // Penalties may leave a light a little inside a limit: back along the
    // way from the (legal) start to the last legal point.
    const std::vector<double> x0 = cost->param.From(p);
    auto legal = [&](double t) {
      std::vector<double> xt(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) xt[i] = x0[i] + t * (x[i] - x0[i]);
      cost->param.To(xt.data(), s.min_radius_mm, &c.layout);
      return internal::LayoutPlacementViolationMm(s, c.layout) <=
             0.5 * internal::kPlacementToleranceMm;
    };
    if (!legal(1.0)) {
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 30; ++it)
        (legal(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
      legal(lo);
    }
  } else {
    delete cost;
  }
  std::sort(c.layout.landmarks.begin(), c.layout.landmarks.end(),
            [](const Landmark& a, const Landmark& b) {
              const auto angle = [](const Landmark& l) {
                const double t = std::atan2(l.position_in_station_mm.y(),
                                            l.position_in_station_mm.x());
                return t < 0.0 ? t + 2.0 * M_PI : t;
              };
              return angle(a) < angle(b);
            });
  // Ids counter-clockwise; positions to the tenth of a millimetre, finer
  // than a station is built and the same on every machine.
  for (std::size_t i = 0; i < c.layout.landmarks.size(); ++i) {
    c.layout.landmarks[i].id = static_cast<int>(i) + 1;
    auto& q = c.layout.landmarks[i].position_in_station_mm;
    for (int k = 0; k < 3; ++k) q[k] = std::round(q[k] * 10.0) / 10.0 + 0.0;
  }
  c.score = ScoreLayout(problem, c.layout);
  return c;
}

}  // namespace dockbench::layout
