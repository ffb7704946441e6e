// A light's centre free of its threshold's edge (private to the detector):
// the Gaussian-windowed centroid of SExtractor's windowed positions over
// every pixel around the blob, background subtracted (on a colour frame,
// of the planes' weighted sum rather than the rounded channel). docs/lights.md, "A
// threshold's edge".
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "blob_photometry.h"

namespace dockbench::lights::internal {

// What the window weighs: the detection channel (a colour frame's planes'
// weighted sum where the context has their noise), or a keyed crop's excess
// (the light's channel over the weakest other, a pure-colour light's own
// signal: its weakest channel is flat).
enum class WindowedSignal { kChannel, kExcess };

struct WindowedCentroidResult {
  bool ok = false;  // false: no flux in the window, or it walked off the blob
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // crop pixels
  double sigma_px = 0.0;                                // per axis
};

// crop: a band's crop (BandCrop), its channel (or excess) weighed, its
// labels telling the blob's pixels; k the blob's label, background its local
// level in the signal's units at start, the blob's plain centroid, and window_sigma_px
// the window's Gaussian sigma, narrowed where its reach (3 sigma and a
// pixel) would pass the crop's edge. Where the context has a background map, each
// pixel's level is background plus the map's rise from start to it. The window
// moves by twice its weighted mean offset until it settles, weighing every
// pixel within 3 sigma that is the blob's own or in no component (other
// blobs' pixels are another light's), negative ones too: at its fixed point
// the window is symmetric about the centre, so an error in the background
// level cancels, and no pixel enters or leaves the sum as the light moves on
// the pixel grid, which the thresholded centroid's edge does. Its sigma is
// the fixed point's linearised noise (each pixel's: the frame's pixel
// noise less its level's shot noise, and the pixel's own shot noise; a
// colour frame's planes each at its weight's square; the excess's, its read
// noise and both channels' shot noise), floored at the context's floor.
WindowedCentroidResult WindowedCentroid(const BandCrop& crop, int k, double background,
                                        double window_sigma_px,
                                        const Eigen::Vector2d& start,
                                        const PhotometryContext& x,
                                        WindowedSignal signal = WindowedSignal::kChannel);

}  // namespace dockbench::lights::internal
