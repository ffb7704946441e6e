// Where the LED of a keyed blob is (private to the detector and the second
// look): the centre of its bright core, apart from the structure that
// touches it. docs/lights.md, "The core's centre".
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace dockbench::lights::internal {

struct CoreCentreResult {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // crop pixels
  // How far the core's mean shift lies from the centroid of every bright
  // pixel of the blob (before the flanks' window, which is no structure's
  // doing): what a rim or bracket touching the core pulled that centroid
  // by, and so how uncertain the core's centre is.
  double pull_px = 0.0;
  // Where the core runs on out of the halo's hull into something as bright
  // (the rim), the share of the part's outline that touches it (0: none):
  // the part in view is cut by the structure, its centre the less sure.
  double merged_fraction = 0.0;
};

// channel: the weakest channel (CV_8U or CV_16U) and labels (CV_32S) of a
// crop; k the blob's label, box its bounding box in the crop, centroid the
// weighted centroid of its bright pixels. The core is every pixel within
// 20 % of the brightest in the weakest channel that is the blob's own or
// unkeyed inside the blob's convex hull (the white core a halo surrounds,
// not the rim it runs onto); of its connected parts, the one with the most
// light above that level (the halo's hull may reach over a sliver of
// structure nearer the centroid, which that structure pulls). Its centre:
// the intensity-weighted mean inside a disc of 1.25 times the part's
// largest inscribed radius, moved from the part's centroid until it settles
// (a mean shift), so that a lobe of structure joined to the core pulls it
// by its neck alone. Where nothing touches the core (not merged, the mean
// shift within 2 px of the centroid) the centre is then refined by a
// Gaussian window over the core and its flanks (above a level between the
// core's edge and background, the water's). A core whose brightest pixel
// is under min_core_level has no shape to find: the centroid is returned,
// pull 0.
CoreCentreResult CoreCentre(const cv::Mat& channel, const cv::Mat& labels, int k,
                            const cv::Rect& box, const Eigen::Vector2d& centroid,
                            double background, double min_core_level);

}  // namespace dockbench::lights::internal
