#include "attitude_check.h"

#include <cmath>
#include <sstream>

#include "dockbench/pose/chi_square.h"
#include "dockbench/pose/euler.h"

namespace dockbench::lights::internal {

void RefuseBeyondAttitudePrior(const MatchOptions& options, MatchResult* match) {
  if (!options.attitude_prior || !match->has_pose()) return;
  const AttitudePrior& prior = *options.attitude_prior;
  const YawPitchRollDeg at =
      YawPitchRollFromRotation(match->best.cam_from_station.rotation);
  const double pitch_sigmas =
      std::remainder(at.pitch_deg - prior.pitch_deg, 360.0) / prior.sigma_deg;
  const double roll_sigmas =
      std::remainder(at.roll_deg - prior.roll_deg, 360.0) / prior.sigma_deg;
  const double chi2 = pitch_sigmas * pitch_sigmas + roll_sigmas * roll_sigmas;
  if (chi2 <= ChiSquareQuantile(2, options.gate_sigmas)) return;
  std::ostringstream why;
  why.precision(3);
  why << "the best assignment puts the station at pitch " << at.pitch_deg << " deg, roll "
      << at.roll_deg << " deg, " << std::sqrt(chi2)
      << " sigma from the attitude prior: no assignment consistent with it";
  match->message = why.str();
  match->status = MatchStatus::kNoConsistentAssignment;
  match->alternatives.clear();
}

}  // namespace dockbench::lights::internal
