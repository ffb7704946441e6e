// The light detector on arbitrary small images: 4 header bytes (flags,
// width, height, background level), then 6 bytes per filled disc (centre,
// radius, B, G, R), discs reaching past the edges included, so that cut
// lights, merged ones and specks all occur. Flags: colour key, 16-bit depth,
// gray image, a region of interest, merging. Whatever the image, the detector
// returns a status; every blob it keeps lies inside the image (a light cut
// by the edge: its disc's centre, at most half the blob beyond the edge) with
// finite figures, and every rejection says why; so does a second look
// (second_look.h) at a prediction from the same bytes.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dockbench/lights/detect.h"
#include "dockbench/lights/second_look.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  if (size < 4) return 0;
  const unsigned flags = data[0];
  const int width = 1 + data[1] % 96, height = 1 + data[2] % 96;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar::all(data[3]));
  for (std::size_t i = 4; i + 6 <= size && i < 4 + 6 * 24; i += 6) {
    const cv::Point centre(data[i] % (width + 40) - 20, data[i + 1] % (height + 40) - 20);
    const int radius = data[i + 2] % 24;
    cv::circle(image, centre, radius, cv::Scalar(data[i + 3], data[i + 4], data[i + 5]),
               cv::FILLED, cv::LINE_AA);
  }
  if (flags & 4) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  if (flags & 2)
    image.convertTo(image, image.channels() == 3 ? CV_16UC3 : CV_16UC1, 257.0);

  dockbench::lights::DetectorOptions options;
  if (flags & 1) options.colour_key.colour = "blue";
  if (flags & 8)
    options.roi = cv::Rect(width / 4, height / 4, width - width / 4, height / 2);
  options.merge = (flags & 16)   ? dockbench::lights::MergeMethod::kNone
                  : (flags & 32) ? dockbench::lights::MergeMethod::kKMeans
                                 : dockbench::lights::MergeMethod::kDistance;
  options.expected_lights = 1 + (flags >> 6);
  const dockbench::lights::LightDetection d =
      dockbench::lights::DetectLights(image, options);
  if (d.status != dockbench::lights::DetectionStatus::kOk) {
    FUZZ_CHECK(!d.message.empty());
    return 0;
  }
  FUZZ_CHECK(!d.colour_keyed || (flags & 1));
  for (const auto& b : d.blobs) {
    FUZZ_CHECK(b.centroid_px.allFinite());
    // A light cut by the edge is centred on its disc, which may lie beyond
    // the edge, by at most half the blob's extent across it.
    const double mx = b.border_cut ? 0.5 * b.bbox.width : 0.0;
    const double my = b.border_cut ? 0.5 * b.bbox.height : 0.0;
    FUZZ_CHECK(b.centroid_px.x() >= -0.5 - mx && b.centroid_px.x() <= width - 0.5 + mx);
    FUZZ_CHECK(b.centroid_px.y() >= -0.5 - my && b.centroid_px.y() <= height - 0.5 + my);
    FUZZ_CHECK(std::isfinite(b.centroid_sigma_px) && b.centroid_sigma_px > 0.0);
    FUZZ_CHECK(b.area_px >= 1);
    FUZZ_CHECK(std::isfinite(b.elongation) && b.elongation >= 1.0 - 1e-9);
    FUZZ_CHECK(b.fill > 0.0 && b.fill <= 1.0);
    FUZZ_CHECK(std::isfinite(b.flux) && b.colour_bgr.allFinite());
    FUZZ_CHECK((b.bbox & cv::Rect(0, 0, width, height)) == b.bbox);
  }
  for (const auto& r : d.rejected) FUZZ_CHECK(!r.reason.empty());
  // The second look at a prediction anywhere near the image, with any
  // radius: a light it finds is a blob like the detection's, inside the
  // region of interest.
  const double look_u = (size > 5 ? data[4] : 0) % (width + 20) - 10.0;
  const double look_v = (size > 6 ? data[5] : 0) % (height + 20) - 10.0;
  const double look_radius = (size > 7 ? data[6] : 0) % 60;
  const std::optional<dockbench::lights::Blob> found =
      dockbench::lights::FindKeyedLightNear(image, options, d,
                                            Eigen::Vector2d(look_u, look_v), look_radius);
  if (found) {
    FUZZ_CHECK(d.colour_keyed && found->found_at_prediction);
    FUZZ_CHECK(found->centroid_px.allFinite());
    const cv::Rect region =
        options.roi.area() > 0 ? options.roi : cv::Rect(0, 0, width, height);
    FUZZ_CHECK(found->centroid_px.x() >= region.x - 0.5 &&
               found->centroid_px.x() <= region.x + region.width - 0.5);
    FUZZ_CHECK(found->centroid_px.y() >= region.y - 0.5 &&
               found->centroid_px.y() <= region.y + region.height - 0.5);
    FUZZ_CHECK(std::isfinite(found->centroid_sigma_px) && found->centroid_sigma_px > 0.0);
    FUZZ_CHECK(found->area_px >= 1 && (found->bbox & region) == found->bbox);
    FUZZ_CHECK(std::isfinite(found->flux) && found->colour_bgr.allFinite());
  }
  return 0;
}
