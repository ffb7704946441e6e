#include "dockbench/track/smoother.h"

#include <Eigen/Cholesky>

#include "motion.h"

namespace dockbench::track {

std::vector<std::optional<TrackState>> Smooth(const std::vector<TrackRecord>& records) {
  const int n = static_cast<int>(records.size());
  std::vector<std::optional<TrackState>> out(n);
  // Backwards; `next` is the smoothed state of the later record of the same
  // segment, when there is one.
  std::optional<int> next;
  for (int k = n - 1; k >= 0; --k) {
    const TrackRecord& r = records[k];
    if (r.skipped) {
      next.reset();
      continue;
    }
    if (!next) {
      out[k] = r.updated;
    } else {
      const TrackRecord& later = records[*next];
      const TrackState& smoothed_later = *out[*next];
      // G = P+_k F^T (P-_{k+1})^-1, by a solve with the symmetric P-.
      const Eigen::LDLT<Matrix12d> ldlt(later.predicted.covariance);
      const Matrix12d G = ldlt.solve(later.transition * r.updated.covariance).transpose();
      const Vector12d correction =
          G * internal::Difference(smoothed_later, later.predicted);
      TrackState s = internal::Retract(r.updated, correction);
      Matrix12d P =
          r.updated.covariance +
          G * (smoothed_later.covariance - later.predicted.covariance) * G.transpose();
      s.covariance = 0.5 * (P + P.transpose());
      out[k] = s;
    }
    next = r.starts_segment ? std::optional<int>() : std::optional<int>(k);
  }
  return out;
}

}  // namespace dockbench::track
