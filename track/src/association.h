// Which blob is which light, by the prediction: each light's predicted pixel
// and innovation covariance gate the blobs (Mahalanobis), nearest pairs
// first, one blob per light.
#pragma once

#include <vector>

#include "dockbench/track/tracker.h"
#include "light_update.h"

namespace dockbench::track::internal {

struct Association {
  std::vector<LightUse> lights;                // used ones and those the gate refused
  std::vector<LightMeasurement> measurements;  // the used ones, in their order
  std::vector<int> unassociated_blobs;
};

// by_ids: a blob with a light id is that light, gated; one without is
// unassociated. Otherwise the ids are ignored and the prediction decides;
// a blob no gate takes whose nearest light took no blob is named as that
// light's refused measurement. gate_sq: the 2-dof Mahalanobis bound; the
// options give each light's effective sigma (sigma_floor_px,
// layout_sigma_mm).
Association Associate(const CameraModel& camera, const Layout& layout,
                      const TrackState& predicted, const TrackFrame& frame, bool by_ids,
                      double gate_sq, const TrackerOptions& options);

}  // namespace dockbench::track::internal
