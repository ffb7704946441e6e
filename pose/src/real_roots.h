// Real roots of a small polynomial by recursive isolation: the real roots of
// p lie between consecutive real roots of p', so isolating intervals follow
// from the derivative's roots, and a safeguarded Newton step finds each root.
// For RPnP's degree-7 cost derivative this is several times faster than
// companion-matrix eigenvalues (Eigen's PolynomialSolver), which also computes
// the complex roots we discard. Roots of even multiplicity (no sign change)
// are not reported: for RPnP they would be inflection points, not minima.
#pragma once

namespace dockbench::internal {

constexpr int kMaxRealRootsDegree = 8;

// p[0] + p[1] x + ... + p[degree] x^degree with p[degree] != 0, degree <= 8.
// Writes the real roots in increasing order to roots (capacity degree) and
// returns their count.
int RealPolynomialRoots(const double* p, int degree, double* roots);

}  // namespace dockbench::internal
