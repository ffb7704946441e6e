#include "real_roots.h"

#include <algorithm>
#include <cmath>

namespace dockbench::internal {
namespace {

double Eval(const double* p, int degree, double x) {
  double v = p[degree];
  for (int i = degree - 1; i >= 0; --i) v = v * x + p[i];
  return v;
}

// Root of p in [a, b] where p(a) and p(b) differ in sign: Newton steps,
// falling back to bisection whenever a step leaves the bracket.
double BracketedRoot(const double* p, const double* dp, int degree, double a, double b) {
  double fa = Eval(p, degree, a);
  double x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    const double f = Eval(p, degree, x);
    if (f == 0.0) return x;
    if ((f < 0.0) == (fa < 0.0)) {
      a = x;
      fa = f;
    } else {
      b = x;
    }
    const double d = Eval(dp, degree - 1, x);
    double next = d != 0.0 ? x - f / d : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x)) ||
        b - a <= 1e-15 * std::max(1.0, std::abs(x)))
      return next;
    x = next;
  }
  return x;
}

}  // namespace

int RealPolynomialRoots(const double* p, int degree, double* roots) {
  if (degree < 1) return 0;
  if (degree == 1) {
    roots[0] = -p[0] / p[1];
    return std::isfinite(roots[0]) ? 1 : 0;
  }
  // Cauchy's bound: every root has |x| < 1 + max |p_i / p_degree|.
  double bound = 0.0;
  for (int i = 0; i < degree; ++i) bound = std::max(bound, std::abs(p[i] / p[degree]));
  bound += 1.0;
  if (!std::isfinite(bound)) return 0;
  double dp[kMaxRealRootsDegree];
  for (int i = 1; i <= degree; ++i) dp[i - 1] = i * p[i];
  double critical[kMaxRealRootsDegree];
  const int num_critical = RealPolynomialRoots(dp, degree - 1, critical);
  double edges[kMaxRealRootsDegree + 2];
  int num_edges = 0;
  edges[num_edges++] = -bound;
  for (int i = 0; i < num_critical; ++i)
    if (critical[i] > -bound && critical[i] < bound) edges[num_edges++] = critical[i];
  edges[num_edges++] = bound;
  int count = 0;
  double f_prev = Eval(p, degree, edges[0]);
  for (int i = 1; i < num_edges; ++i) {
    const double f = Eval(p, degree, edges[i]);
    if (f == 0.0) {
      roots[count++] = edges[i];
    } else if (f_prev != 0.0 && (f < 0.0) != (f_prev < 0.0)) {
      roots[count++] = BracketedRoot(p, dp, degree, edges[i - 1], edges[i]);
    }
    f_prev = f;
  }
  return count;
}

}  // namespace dockbench::internal
