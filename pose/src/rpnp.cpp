#include "dockbench/pose/rpnp.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "real_roots.h"

namespace dockbench {
namespace rpnp_internal {

std::array<double, 5> QuarticCoefficients(double c1, double c2, double c3, double s1,
                                          double s2, double D1, double D2, double D3) {
  const double A1 = (D2 / D1) * (D2 / D1);
  const double A2 = A1 * s1 * s1 - s2 * s2;
  const double A3 = c2 * c3 - c1;
  const double A4 = c1 * c3 - c2;
  const double A6 = (D3 * D3 - D1 * D1 - D2 * D2) / (2.0 * D1 * D1);
  const double A7 = 1.0 - c1 * c1 - c2 * c2 + c1 * c2 * c3 + A6 * s1 * s1;
  return {A6 * A6 - A1 * c3 * c3, 2.0 * (A3 * A6 - A1 * A4 * c3),
          A3 * A3 + 2.0 * A6 * A7 - A1 * A4 * A4 - A2 * c3 * c3,
          2.0 * (A3 * A7 - A2 * A4 * c3), A7 * A7 - A2 * A4 * A4};
}

}  // namespace rpnp_internal

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Orthonormal basis [a, ., .] with a fixed helper, as the original does, so the
// intermediate frames are reproducible.
Mat3 BasisFromAxis(const Vec3& a) {
  Vec3 y, z;
  if (std::abs(a.y()) < std::abs(a.z())) {
    z = a.cross(Vec3::UnitY()).normalized();
    y = z.cross(a).normalized();
  } else {
    y = Vec3::UnitZ().cross(a).normalized();
    z = a.cross(y).normalized();
  }
  Mat3 basis;
  basis << a, y, z;
  return basis;
}

// Polynomial in increasing powers: p[0] + p[1] x + ...
double PolyEval(const double* p, int degree, double x) {
  double v = p[degree];
  for (int i = degree - 1; i >= 0; --i) v = v * x + p[i];
  return v;
}

RpnpResult Fail(PoseStatus status, std::string message) {
  RpnpResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

// Absolute orientation without scale (Kabsch / Umeyama): Y ~ R P + t.
Rigid3d AlignPoints(const std::vector<Vec3>& P, const std::vector<Vec3>& Y) {
  const std::size_t n = P.size();
  Vec3 mp = Vec3::Zero(), my = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mp += P[i];
    my += Y[i];
  }
  mp /= static_cast<double>(n);
  my /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) cov += (Y[i] - my) * (P[i] - mp).transpose();
  const Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  Rigid3d out;
  out.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  out.translation = my - out.rotation * mp;
  return out;
}

// Returns true when some two points coincide (sort by x, compare neighbours
// within tol along x: O(n log n)).
bool FindCoincident(const std::vector<Vec3>& P, double tol, int* a, int* b) {
  std::vector<int> order(P.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int i, int j) { return P[i].x() < P[j].x(); });
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      if (P[order[j]].x() - P[order[i]].x() > tol) break;
      if ((P[order[j]] - P[order[i]]).norm() <= tol) {
        *a = std::min(order[i], order[j]);
        *b = std::max(order[i], order[j]);
        return true;
      }
    }
  }
  return false;
}

}  // namespace

bool RpnpOptions::Validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (forced_axis_pair && (forced_axis_pair->first < 0 || forced_axis_pair->second < 0 ||
                           forced_axis_pair->first == forced_axis_pair->second))
    return fail("forced_axis_pair: two different non-negative indices required");
  if (exhaustive_pair_search_max_n < 0)
    return fail("exhaustive_pair_search_max_n: must be >= 0");
  if (!(min_bearing_spread_rad >= 0.0))
    return fail("min_bearing_spread_rad: must be >= 0");
  if (!(degeneracy_tolerance >= 0.0 && degeneracy_tolerance < 1.0))
    return fail("degeneracy_tolerance: must be in [0, 1)");
  return true;
}

namespace {

// The correspondences' count and values, and the station points' geometry
// (coincident, collinear); nullopt when they can be solved.
std::optional<RpnpResult> CheckCorrespondences(const std::vector<Vec3>& P,
                                               const std::vector<Eigen::Vector2d>& m,
                                               const RpnpOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Fail(PoseStatus::kInvalidOptions, why);
  if (P.size() != m.size())
    return Fail(PoseStatus::kInvalidInput, "points and image points differ in count (" +
                                               std::to_string(P.size()) + " vs " +
                                               std::to_string(m.size()) + ")");
  const int n = static_cast<int>(P.size());
  if (n < 4)
    return Fail(PoseStatus::kTooFewPoints,
                "RPnP needs at least 4 correspondences, got " + std::to_string(n));
  for (int i = 0; i < n; ++i)
    if (!P[i].allFinite() || !m[i].allFinite())
      return Fail(PoseStatus::kNonFiniteInput,
                  "correspondence " + std::to_string(i) + " has a non-finite value");
  // Degeneracy of the station points: coincident or collinear.
  Vec3 centroid = Vec3::Zero();
  for (const auto& p : P) centroid += p;
  centroid /= n;
  Mat3 scatter = Mat3::Zero();
  for (const auto& p : P) scatter += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> scatter_eig(scatter, Eigen::EigenvaluesOnly);
  const Vec3 ev = scatter_eig.eigenvalues().cwiseMax(0.0);  // ascending
  const double extent = std::sqrt(ev(2) / n);
  if (!(extent > 0.0))
    return Fail(PoseStatus::kDegenerate, "all station points coincide");
  int ca = -1, cb = -1;
  if (FindCoincident(P, options.degeneracy_tolerance * extent, &ca, &cb))
    return Fail(PoseStatus::kDegenerate, "station points " + std::to_string(ca) +
                                             " and " + std::to_string(cb) + " coincide");
  if (!(std::sqrt(ev(1)) > options.degeneracy_tolerance * std::sqrt(ev(2))))
    return Fail(PoseStatus::kDegenerate, "station points are collinear");
  return std::nullopt;
}

// Step 1: the rotation-axis pair, the two bearings farthest apart (or the
// forced one), ordered by station coordinates so that the result does not
// depend on the input's order; nullopt on success.
std::optional<RpnpResult> ChooseAxisPair(const std::vector<Vec3>& P,
                                         const std::vector<Vec3>& b,
                                         const RpnpOptions& options, int* i1_out,
                                         int* i2_out) {
  const int n = static_cast<int>(P.size());
  int i1 = 0, i2 = 1;
  if (options.forced_axis_pair) {
    i1 = options.forced_axis_pair->first;
    i2 = options.forced_axis_pair->second;
    if (i1 >= n || i2 >= n)
      return Fail(
          PoseStatus::kInvalidOptions,
          "forced_axis_pair: index out of range for " + std::to_string(n) + " points");
  } else if (n <= options.exhaustive_pair_search_max_n) {
    double best = 2.0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double c = b[i].dot(b[j]);
        if (c < best) {
          best = c;
          i1 = i;
          i2 = j;
        }
      }
  } else {
    Vec3 mean = Vec3::Zero();
    for (const auto& v : b) mean += v;
    double worst = 2.0;
    for (int i = 0; i < n; ++i)
      if (b[i].dot(mean) < worst) worst = b[i].dot(mean), i1 = i;
    worst = 2.0;
    for (int i = 0; i < n; ++i)
      if (i != i1 && b[i].dot(b[i1]) < worst) worst = b[i].dot(b[i1]), i2 = i;
  }
  // Which end of the axis is i1 changes the cost function under noise.
  if (!options.forced_axis_pair &&
      std::lexicographical_compare(P[i2].data(), P[i2].data() + 3, P[i1].data(),
                                   P[i1].data() + 3))
    std::swap(i1, i2);
  *i1_out = i1;
  *i2_out = i2;
  return std::nullopt;
}

// Steps 3-4: the quartics of every third point and the minima of their
// summed squares (the roots of its derivative where it rises); nullopt on
// success.
std::optional<RpnpResult> CostMinima(const std::vector<Vec3>& P,
                                     const std::vector<Vec3>& b, int i1, int i2,
                                     double c1, double s1, double D1,
                                     std::vector<double>* minima) {
  const int n = static_cast<int>(P.size());
  double dH[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // increasing powers, degree 7
  for (int j = 0; j < n; ++j) {
    if (j == i1 || j == i2) continue;
    const double c2 = std::clamp(b[i1].dot(b[j]), -1.0, 1.0);
    const double c3 = std::clamp(b[i2].dot(b[j]), -1.0, 1.0);
    const double s2 = std::sqrt(1.0 - c2 * c2);
    const double D2 = (P[i1] - P[j]).norm();
    const double D3 = (P[i2] - P[j]).norm();
    const auto q = rpnp_internal::QuarticCoefficients(c1, c2, c3, s1, s2, D1, D2, D3);
    // h in increasing powers and its derivative.
    const double h[5] = {q[4], q[3], q[2], q[1], q[0]};
    const double hd[4] = {h[1], 2 * h[2], 3 * h[3], 4 * h[4]};
    for (int a = 0; a < 5; ++a)
      for (int c = 0; c < 4; ++c) dH[a + c] += h[a] * hd[c];
  }
  double scale = 0.0;
  for (double v : dH) scale = std::max(scale, std::abs(v));
  if (!(scale > 0.0) || !std::isfinite(scale))
    return Fail(PoseStatus::kDegenerate, "the RPnP cost polynomial vanishes");
  int degree = 7;
  while (degree > 0 && std::abs(dH[degree]) <= 1e-14 * scale) --degree;
  if (degree < 1)
    return Fail(PoseStatus::kDegenerate, "the RPnP cost polynomial is constant");
  double coeffs[8];
  for (int i = 0; i <= degree; ++i) coeffs[i] = dH[i] / scale;
  double roots[8];
  const int num_roots = internal::RealPolynomialRoots(coeffs, degree, roots);
  // Minima of H are the roots of H' where H' goes from negative to positive.
  double d2H[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int i = 1; i <= degree; ++i) d2H[i - 1] = i * coeffs[i];
  for (int i = 0; i < num_roots; ++i)
    if (PolyEval(d2H, degree - 1, roots[i]) > 0.0) minima->push_back(roots[i]);
  if (minima->empty())
    return Fail(PoseStatus::kNoSolution, "the RPnP cost has no minimum");
  return std::nullopt;
}

// What the candidates at the minima share: the bearings, the axis pair and
// the points in the intermediate frame with P_i1 P_i2 on its x-axis.
struct AxisFrame {
  const std::vector<Vec3>& P;
  const std::vector<Eigen::Vector2d>& m;
  const std::vector<Vec3>& b;
  int i1, i2;
  double c1, D1;
  std::vector<Vec3> Q;
};

// Step 5: the pose at one minimum x, nullopt when it is not finite or puts a
// point behind the camera.
std::optional<RpnpCandidate> CandidateAt(const AxisFrame& f, double x) {
  const int n = static_cast<int>(f.P.size());
  const Vec3 r1 = ((f.c1 + x) * f.b[f.i2] - f.b[f.i1]).normalized();
  if (!r1.allFinite()) return std::nullopt;
  const Mat3 Rx = BasisFromAxis(r1);
  const Vec3 k1 = Rx.col(0), k2 = Rx.col(1), k3 = Rx.col(2);
  Mat6 AtA = Mat6::Zero();
  // Object coordinates in units of D1 keep the normal matrix well scaled
  // (its null vector is what we need, and mm-sized entries next to 1 cost digits).
  const double inv_d1 = 1.0 / f.D1;
  for (int j = 0; j < n; ++j) {
    const double qx = f.Q[j].x() * inv_d1, qy = f.Q[j].y() * inv_d1,
                 qz = f.Q[j].z() * inv_d1;
    const Vec3 gc = qy * k2 + qz * k3;   // multiplies cos(alpha)
    const Vec3 gs = -qz * k2 + qy * k3;  // multiplies sin(alpha)
    const Vec3 g1 = qx * k1;             // constant part
    const double u = f.m[j].x(), v = f.m[j].y();
    Vec6 row_u, row_v;
    row_u << u * gc.z() - gc.x(), u * gs.z() - gs.x(), -1.0, 0.0, u, u * g1.z() - g1.x();
    row_v << v * gc.z() - gc.y(), v * gs.z() - gs.y(), 0.0, -1.0, v, v * g1.z() - g1.y();
    AtA.noalias() += row_u * row_u.transpose();
    AtA.noalias() += row_v * row_v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(AtA);
  Vec6 w = eig.eigenvectors().col(0);
  if (!(std::abs(w(5)) > 1e-300)) return std::nullopt;
  w /= w(5);
  const double c = w(0), s = w(1);
  const Vec3 t = f.D1 * Vec3(w(2), w(3), w(4));
  std::vector<Vec3> Y(n);
  for (int j = 0; j < n; ++j) {
    const Vec3 Xc = f.Q[j].x() * k1 + (c * f.Q[j].y() - s * f.Q[j].z()) * k2 +
                    (s * f.Q[j].y() + c * f.Q[j].z()) * k3 + t;
    Y[j] = Xc.norm() * f.b[j];
  }
  RpnpCandidate cand;
  cand.root_x = x;
  cand.cam_from_station = AlignPoints(f.P, Y);
  if (!cand.cam_from_station.AllFinite()) return std::nullopt;
  double err = 0.0;
  for (int j = 0; j < n; ++j) {
    const Vec3 Xc = cand.cam_from_station * f.P[j];
    if (!(Xc.z() > 0.0)) return std::nullopt;
    err += (Xc.head<2>() / Xc.z() - f.m[j]).norm();
  }
  cand.mean_reprojection_error = err / n;
  return cand;
}

}  // namespace

RpnpResult SolveRpnp(const std::vector<Eigen::Vector3d>& P,
                     const std::vector<Eigen::Vector2d>& m, const RpnpOptions& options) {
  if (auto failed = CheckCorrespondences(P, m, options)) return *failed;
  const int n = static_cast<int>(P.size());
  // Bearings.
  std::vector<Vec3> b(n);
  for (int i = 0; i < n; ++i) b[i] = Vec3(m[i].x(), m[i].y(), 1.0).normalized();
  int i1 = 0, i2 = 1;
  if (auto failed = ChooseAxisPair(P, b, options, &i1, &i2)) return *failed;
  const double c1 = std::clamp(b[i1].dot(b[i2]), -1.0, 1.0);
  const double spread = std::acos(c1);
  RpnpResult result;
  result.axis_i1 = i1;
  result.axis_i2 = i2;
  if (!(spread > options.min_bearing_spread_rad))
    return Fail(
        PoseStatus::kDegenerate,
        "all points project to (almost) the same image point: widest bearing angle " +
            std::to_string(spread) + " rad");
  const double s1 = std::sqrt(1.0 - c1 * c1);
  // Step 2: intermediate object frame with P_i1 P_i2 on its x-axis.
  const Vec3 p0 = 0.5 * (P[i1] + P[i2]);
  const Mat3 Ro = BasisFromAxis((P[i2] - p0).normalized());
  AxisFrame frame{P, m, b, i1, i2, c1, (P[i1] - P[i2]).norm(), std::vector<Vec3>(n)};
  for (int i = 0; i < n; ++i) frame.Q[i] = Ro.transpose() * (P[i] - p0);
  std::vector<double> minima;
  if (auto failed = CostMinima(P, b, i1, i2, c1, s1, frame.D1, &minima)) return *failed;
  for (double x : minima)
    if (auto candidate = CandidateAt(frame, x)) result.candidates.push_back(*candidate);
  if (result.candidates.empty())
    return Fail(PoseStatus::kNoSolution,
                "no RPnP candidate puts every point in front of the camera");
  std::sort(result.candidates.begin(), result.candidates.end(),
            [](const RpnpCandidate& a, const RpnpCandidate& b2) {
              return a.mean_reprojection_error < b2.mean_reprojection_error;
            });
  result.status = PoseStatus::kOk;
  return result;
}

}  // namespace dockbench
