// Whether the lights can be seen and told apart from one camera pose:
// inside the image, facing the camera within their emission half-angle,
// bright enough after Beer-Lambert attenuation, and separated by more than a
// blob's diameter.
#pragma once

#include <vector>

#include "dockbench/layout/envelope.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::layout {

struct Detectability {
  int num_lights = 0;
  int in_image = 0, facing = 0,
      detected = 0;                  // detected: in image, facing and above threshold
  double min_separation_px = 0.0;    // between any two projected lights
  double blob_diameter_px = 0.0;     // the largest blob
  double min_irradiance = 0.0;       // of the facing lights, relative units
  bool separable = false;            // min separation > blob diameter
  std::vector<bool> light_detected;  // per light, layout order
  bool all_usable() const { return detected == num_lights && separable; }
};

// Relative irradiance of a light at range_m: intensity * exp(-c d) / d^2.
double ReceivedIrradiance(double relative_intensity, double attenuation_per_m,
                          double range_m);

// The range (m) at which an on-axis light drops to the detection threshold.
double MaxUsableRangeM(const Envelope& envelope, const WaterType& water);

Detectability EvaluateDetectability(const CameraModel& camera, const Layout& layout,
                                    const Rigid3d& cam_from_station,
                                    const Envelope& envelope, const WaterType& water);

}  // namespace dockbench::layout
