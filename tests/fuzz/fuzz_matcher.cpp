// The light matcher on arbitrary blob sets: each 8 bytes give a blob
// (u, v in 1/16 px, area, colour); the first byte says whether the image
// is in colour and whether a predicted pose is given. Whatever the blobs,
// the matcher returns a status; a pose comes with a valid, one-to-one
// assignment and finite numbers.
#include <cmath>
#include <set>
#include <string>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/lights/match.h"
#include "dockbench/pose/synthetic.h"
#include "fuzz_check.h"

namespace {

const dockbench::lights::LightMatcher& Matcher() {
  static const dockbench::lights::LightMatcher matcher = [] {
    std::string error;
    const auto camera = dockbench::io::ReadCameraFile(
        DOCKBENCH_FIXTURES_DIR "/cameras/synthetic_1280x960.yaml", &error);
    const auto layout = dockbench::io::ReadLayoutFile(
        DOCKBENCH_FIXTURES_DIR "/layouts/ring8_distinguished.yaml", &error);
    // A bounded search: with at most 40 hypotheses an input costs
    // milliseconds even under the sanitizers (the default, 20000, can take
    // seconds there on a few blobs off any ring); truncation is a path too.
    dockbench::lights::MatchOptions options;
    options.max_hypotheses = 40;
    return *dockbench::lights::LightMatcher::Create(*camera, *layout, options, &error);
  }();
  return matcher;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned flags = data[0];
  std::vector<dockbench::lights::Blob> blobs;
  // At most 12 blobs: the matcher's cost grows with the 5-subsets of blobs.
  for (std::size_t i = 1; i + 8 <= size && blobs.size() < 12; i += 8) {
    dockbench::lights::Blob b;
    b.centroid_px = Eigen::Vector2d((data[i] | data[i + 1] << 8) / 16.0,
                                    (data[i + 2] | data[i + 3] << 8) / 16.0);
    b.area_px = 1 + data[i + 4];
    b.centroid_sigma_px = 0.05;
    b.colour_bgr = Eigen::Vector3d(data[i + 5], data[i + 6], data[i + 7]);
    blobs.push_back(b);
  }
  std::optional<dockbench::Rigid3d> predicted;
  if (flags & 2)
    predicted = dockbench::MakeCamFromStation({0.0, 0.0, 0.0}, {0.0, 0.0, 6000.0});
  const dockbench::lights::MatchResult r =
      Matcher().Match(blobs, (flags & 1) != 0, predicted);
  FUZZ_CHECK(std::string(dockbench::lights::MatchStatusName(r.status)) != "unknown");
  if (!r.has_pose()) return 0;
  std::set<int> used;
  int matched = 0;
  for (int b : r.best.blob_of_light) {
    if (b < 0) continue;
    FUZZ_CHECK(b < static_cast<int>(blobs.size()));
    FUZZ_CHECK(used.insert(b).second);
    ++matched;
  }
  FUZZ_CHECK(matched == r.best.matched);
  FUZZ_CHECK(r.best.cam_from_station.AllFinite() && std::isfinite(r.best.score));
  for (const auto& u : r.unmatched)
    FUZZ_CHECK(u.blob >= 0 && u.blob < static_cast<int>(blobs.size()));
  return 0;
}
