// Pose solvers side by side: dockbench RPnP (+ refinement) against OpenCV's
// solvePnP methods (with and without solvePnPRefineLM), on the same seeded
// inputs. Accuracy is computed once per (scene, method) and attached to the
// timing rows as counters; --markdown=FILE writes the table of
// docs/benchmarks.md with the time ratios to dockbench.
//
//   ./build/bench/pose_bench --markdown=docs/benchmarks-pose.md
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "dockbench/io/report_format.h"
#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rpnp.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench {
namespace {

constexpr double kGrossRad = 10.0 * M_PI / 180.0;

struct Trial {
  Rigid3d truth;
  std::vector<Eigen::Vector2d> pixels;
  AttitudePrior prior;  // truth's pitch/roll + N(0, 1 deg)
};

struct Scene {
  std::string name;
  CameraModel camera;
  std::vector<Eigen::Vector3d> points;
  std::vector<Trial> trials;
  double sigma_px = 0;  // the pixel noise the trials were drawn with
  double crlb_rot_rms_deg = 0, crlb_pos_rms_mm = 0;
};

Scene MakeScene(const std::string& name, std::vector<Eigen::Vector3d> points,
                double range_mm, double sigma_px, int num_trials, std::uint64_t seed) {
  Scene s;
  s.name = name;
  s.camera = MakePinholeCamera(1000.0, 1280, 960);
  s.points = std::move(points);
  s.sigma_px = sigma_px;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> prior_noise(0.0, 1.0);
  DockingPoseSampler sampler;
  sampler.range_mm = range_mm;
  double rot = 0, pos = 0;
  for (int k = 0; k < num_trials; ++k) {
    Trial t;
    t.truth = SampleDockingPose(s.camera, sampler, &rng);
    t.pixels = AddPixelNoise(*ProjectPoints(s.camera, s.points, t.truth), sigma_px, &rng);
    const YawPitchRollDeg ypr = YawPitchRollFromRotation(t.truth.rotation);
    t.prior = {ypr.pitch_deg + prior_noise(rng), ypr.roll_deg + prior_noise(rng), 1.0};
    const PoseCovariance b = CramerRaoBound(s.camera, s.points, t.truth, sigma_px);
    rot += b.rotation_rms_rad * b.rotation_rms_rad;
    pos += b.position_rms_mm * b.position_rms_mm;
    s.trials.push_back(std::move(t));
  }
  s.crlb_rot_rms_deg = std::sqrt(rot / num_trials) * 180.0 / M_PI;
  s.crlb_pos_rms_mm = std::sqrt(pos / num_trials);
  return s;
}

// A method maps one trial to a pose (nullopt = failure).
using Method = std::function<std::optional<Rigid3d>(const Scene&, const Trial&)>;

std::vector<std::pair<std::string, Method>> Methods(bool planar) {
  std::vector<std::pair<std::string, Method>> m;
  m.emplace_back("dockbench RPnP",
                 [](const Scene& s, const Trial& t) -> std::optional<Rigid3d> {
                   std::vector<Eigen::Vector2d> normalized(t.pixels.size());
                   for (std::size_t i = 0; i < t.pixels.size(); ++i)
                     normalized[i] = Unproject(s.camera, t.pixels[i]).normalized;
                   const RpnpResult r = SolveRpnp(s.points, normalized);
                   if (!r.ok()) return std::nullopt;
                   return r.candidates[0].cam_from_station;
                 });
  m.emplace_back("dockbench RPnP + refine",
                 [](const Scene& s, const Trial& t) -> std::optional<Rigid3d> {
                   PoseEstimatorOptions o;
                   o.compute_covariance = false;
                   o.pixel_sigma_px = s.sigma_px;
                   const PoseEstimate e = EstimatePose(s.camera, s.points, t.pixels, o);
                   if (!e.ok()) return std::nullopt;
                   return e.best().cam_from_station;
                 });
  m.emplace_back("dockbench RPnP + refine + covariance",
                 [](const Scene& s, const Trial& t) -> std::optional<Rigid3d> {
                   PoseEstimatorOptions o;
                   o.pixel_sigma_px = s.sigma_px;
                   const PoseEstimate e = EstimatePose(s.camera, s.points, t.pixels, o);
                   if (!e.ok()) return std::nullopt;
                   return e.best().cam_from_station;
                 });
  if (planar)
    m.emplace_back("dockbench RPnP + refine + 1 deg attitude prior",
                   [](const Scene& s, const Trial& t) -> std::optional<Rigid3d> {
                     PoseEstimatorOptions o;
                     o.compute_covariance = false;
                     o.pixel_sigma_px = s.sigma_px;
                     o.refine_options.attitude_prior = t.prior;
                     const PoseEstimate e = EstimatePose(s.camera, s.points, t.pixels, o);
                     if (!e.ok()) return std::nullopt;
                     return e.best().cam_from_station;
                   });
  for (auto method : {peer::OpenCvPnpMethod::kIterative, peer::OpenCvPnpMethod::kEpnp,
                      peer::OpenCvPnpMethod::kSqpnp, peer::OpenCvPnpMethod::kIppe}) {
    if (method == peer::OpenCvPnpMethod::kIppe && !planar) continue;
    for (bool lm : {false, true}) {
      std::string name = std::string("OpenCV ") + peer::OpenCvPnpMethodName(method) +
                         (lm ? " + RefineLM" : "");
      m.emplace_back(
          name, [method, lm](const Scene& s, const Trial& t) -> std::optional<Rigid3d> {
            const peer::OpenCvPnpResult r =
                peer::SolveOpenCvPnp(s.camera, s.points, t.pixels, method, lm);
            if (!r.ok()) return std::nullopt;
            return r.best().cam_from_station;
          });
    }
  }
  return m;
}

struct Accuracy {
  double median_rot_deg = 0, rms_rot_deg = 0, median_pos_mm = 0, rms_pos_mm = 0;
  double gross_percent = 0, failed_percent = 0;
};

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

Accuracy Evaluate(const Scene& s, const Method& method) {
  std::vector<double> rot, pos;
  int gross = 0, failed = 0;
  for (const auto& t : s.trials) {
    const auto pose = method(s, t);
    if (!pose || !pose->AllFinite()) {
      ++failed;
      continue;
    }
    const double r = RotationDistanceRad(pose->rotation, t.truth.rotation);
    rot.push_back(r * 180.0 / M_PI);
    pos.push_back((pose->translation - t.truth.translation).norm());
    gross += !(r <= kGrossRad);
  }
  Accuracy a;
  a.median_rot_deg = Median(rot);
  a.median_pos_mm = Median(pos);
  double sr = 0, sp = 0;
  for (double v : rot) sr += v * v;
  for (double v : pos) sp += v * v;
  a.rms_rot_deg = std::sqrt(sr / std::max<std::size_t>(1, rot.size()));
  a.rms_pos_mm = std::sqrt(sp / std::max<std::size_t>(1, pos.size()));
  a.gross_percent = 100.0 * gross / s.trials.size();
  a.failed_percent = 100.0 * failed / s.trials.size();
  return a;
}

struct Row {
  std::string scene, method;
  Accuracy accuracy;
  double crlb_rot_deg = 0, crlb_pos_mm = 0;
  double time_us = 0;
};

// Captures each benchmark's time per iteration for the Markdown table.
class CapturingReporter : public benchmark::ConsoleReporter {
 public:
  // Without colour codes: the output is kept in docs/bench, and
  // --benchmark_color only reaches the library's own reporter.
  CapturingReporter() : ConsoleReporter(OO_Tabular) {}
  std::map<std::string, double> time_us;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration)
        time_us[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
};

using io::report_format::Fixed;

}  // namespace
}  // namespace dockbench

int main(int argc, char** argv) {
  using namespace dockbench;
  std::string markdown;
  int trials = 500;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--markdown=", 11) == 0)
      markdown = argv[i] + 11;
    else if (std::strncmp(argv[i], "--trials=", 9) == 0)
      trials = std::atoi(argv[i] + 9);
    else
      rest.push_back(argv[i]);
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());

  const auto ring = MakePaperStationLayout().Positions();
  std::mt19937_64 point_rng(20);
  auto random_points = [&](int n) {
    std::uniform_real_distribution<double> u(-1000, 1000);
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(u(point_rng), u(point_rng), u(point_rng));
    return p;
  };
  std::vector<Scene> scenes;
  std::uint64_t seed = 1000;
  for (double range : {3.0, 5.0, 10.0, 15.0})
    for (double sigma : {1.0, 3.0})
      scenes.push_back(MakeScene(
          "ring n=8, " + Fixed(range, 0) + " m, sigma " + Fixed(sigma, 0) + " px", ring,
          range * 1000, sigma, trials, seed++));
  for (int n : {20, 100})
    scenes.push_back(MakeScene("non-planar n=" + std::to_string(n) + ", 6 m, sigma 1 px",
                               random_points(n), 6000, 1.0, trials, seed++));

  std::vector<Row> rows;
  for (const auto& scene : scenes) {
    const bool planar = FitLayoutPlane(scene.points).planar;
    for (const auto& [name, method] : Methods(planar)) {
      Row row{scene.name,
              name,
              Evaluate(scene, method),
              scene.crlb_rot_rms_deg,
              scene.crlb_pos_rms_mm,
              0};
      const std::string bench_name = scene.name + " | " + name;
      const Scene* sp = &scene;
      const Method m = method;
      const Accuracy acc = row.accuracy;
      benchmark::RegisterBenchmark(bench_name.c_str(), [sp, m,
                                                        acc](benchmark::State& state) {
        std::size_t k = 0;
        for (auto _ : state) {
          auto pose = m(*sp, sp->trials[k]);
          benchmark::DoNotOptimize(pose);
          k = (k + 1) % sp->trials.size();
        }
        state.counters["med_rot_deg"] = acc.median_rot_deg;
        state.counters["rms_rot_deg"] = acc.rms_rot_deg;
        state.counters["med_pos_mm"] = acc.median_pos_mm;
        state.counters["gross_pct"] = acc.gross_percent;
      })->Unit(benchmark::kMicrosecond);
      rows.push_back(row);
    }
  }
  CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  if (markdown.empty()) return 0;
  std::ostringstream md;
  md << "<!-- Generated by: ./build/bench/pose_bench --markdown=" << markdown
     << " --trials=" << trials << " (seeded; " << trials
     << " trials per scene; f = 1000 px, 1280 x 960; "
     << "yaw/pitch uniform +-40 deg, roll +-180 deg, station centre within half the "
        "field) -->\n\n";
  std::string current;
  double reference_us = 0;
  for (auto& row : rows) {
    row.time_us = reporter.time_us[row.scene + " | " + row.method];
    if (row.scene != current) {
      current = row.scene;
      reference_us = 0;
      for (const auto& r : rows)
        if (r.scene == current && r.method == "dockbench RPnP + refine")
          reference_us = reporter.time_us[r.scene + " | " + r.method];
      md << "\n### " << current << "\n\nCramer-Rao bound (RMS over the trials): rotation "
         << Fixed(row.crlb_rot_deg, 3) << " deg, position " << Fixed(row.crlb_pos_mm, 2)
         << " mm.\n\n"
         << "| method | median time (us) | time / dockbench RPnP+refine | median rot "
            "(deg) | RMS rot "
            "(deg) | RMS rot / bound | median pos (mm) | RMS pos (mm) | RMS pos / bound "
            "| gross "
            "(%) | failed (%) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    const auto& a = row.accuracy;
    md << "| " << row.method << " | " << Fixed(row.time_us, 2) << " | "
       << Fixed(row.time_us / reference_us, 2) << " | " << Fixed(a.median_rot_deg, 3)
       << " | " << Fixed(a.rms_rot_deg, 3) << " | "
       << Fixed(a.rms_rot_deg / row.crlb_rot_deg, 2) << " | " << Fixed(a.median_pos_mm, 2)
       << " | " << Fixed(a.rms_pos_mm, 2) << " | "
       << Fixed(a.rms_pos_mm / row.crlb_pos_mm, 2) << " | " << Fixed(a.gross_percent, 1)
       << " | " << Fixed(a.failed_percent, 1) << " |\n";
  }
  std::ofstream(markdown) << md.str();
  return 0;
}
