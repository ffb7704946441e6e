#include "dockbench/render/render.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "blurred_disc.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench::render {
namespace {

struct Emitter {
  Eigen::Vector2d pixel;
  double radius_px;
  Eigen::Vector3d surface_bgr;  // after attenuation and emission falloff
  double halo_flux_fraction;
  double halo_sigma_px;
};

// The share of a pixel dx, dy from a disk's centre that the disk of radius
// r covers, on supersample x supersample points at its edge.
double DiskCoverage(double dx, double dy, double r, int supersample) {
  const double d = std::hypot(dx, dy);
  if (d <= r - 0.75) return 1.0;
  if (d >= r + 0.75) return 0.0;
  const double step = 1.0 / supersample;
  int inside = 0;
  for (int i = 0; i < supersample; ++i)
    for (int j = 0; j < supersample; ++j) {
      const double sx = dx - 0.5 + (j + 0.5) * step, sy = dy - 0.5 + (i + 0.5) * step;
      inside += (sx * sx + sy * sy <= r * r);
    }
  return static_cast<double>(inside) / (supersample * supersample);
}

// Adds a disk and its halo: the halo to a CV_32FC3 layer the PSF blurs
// later, the disk to sharp through the PSF and integrated over each pixel
// (blurred_disc.h); without a PSF, to the layer, supersampled at its edge.
void DrawEmitter(const Emitter& e, int supersample, double psf_sigma_px, cv::Mat* layer,
                 cv::Mat* sharp) {
  const double r = std::max(e.radius_px, 0.05);
  const double reach = std::max(r + 1.5, r + 4.0 * e.halo_sigma_px);
  const int c0 = std::max(0, static_cast<int>(std::floor(e.pixel.x() - reach)));
  const int c1 =
      std::min(layer->cols - 1, static_cast<int>(std::ceil(e.pixel.x() + reach)));
  const int r0 = std::max(0, static_cast<int>(std::floor(e.pixel.y() - reach)));
  const int r1 =
      std::min(layer->rows - 1, static_cast<int>(std::ceil(e.pixel.y() + reach)));
  if (c0 > c1 || r0 > r1) return;
  const bool blurred = psf_sigma_px > 0.0;
  if (blurred)
    internal::AddBlurredDisc(e.pixel, internal::BlurredDisc(r, psf_sigma_px),
                             e.surface_bgr, supersample, sharp);
  const double disk_flux = M_PI * r * r;
  const double halo_peak =
      e.halo_flux_fraction * disk_flux / (2.0 * M_PI * e.halo_sigma_px * e.halo_sigma_px);
  const double inv_two_s2 = 1.0 / (2.0 * e.halo_sigma_px * e.halo_sigma_px);
  for (int row = r0; row <= r1; ++row) {
    auto* px = layer->ptr<cv::Vec3f>(row);
    for (int col = c0; col <= c1; ++col) {
      const double dx = col - e.pixel.x(), dy = row - e.pixel.y();
      const double coverage = blurred ? 0.0 : DiskCoverage(dx, dy, r, supersample);
      const double w = coverage + halo_peak * std::exp(-(dx * dx + dy * dy) * inv_two_s2);
      if (w <= 0.0) continue;
      for (int ch = 0; ch < 3; ++ch)
        px[col][ch] += static_cast<float>(w * e.surface_bgr[ch]);
    }
  }
}

// The rim's ring (RimStructure) filled into the layer, its outline from 360
// projected points of each circle; none unless every point is in front of
// the camera and projects.
void DrawRim(const CameraModel& camera, const Rigid3d& cam_from_station,
             const RimStructure& rim, cv::Mat* layer) {
  if (!(rim.outer_radius_mm > 0.0)) return;
  constexpr int kPoints = 360;
  std::vector<std::vector<cv::Point>> outlines(2);
  for (int circle = 0; circle < 2; ++circle) {
    const double radius = circle == 0 ? rim.outer_radius_mm : rim.inner_radius_mm;
    for (int i = 0; i < kPoints; ++i) {
      const double a = 2.0 * M_PI * i / kPoints;
      const Eigen::Vector3d p_cam =
          cam_from_station *
          Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0.0);
      if (!(p_cam.z() > 1.0)) return;
      const auto pixel = Project(camera, p_cam);
      if (!pixel || !pixel->allFinite() || pixel->cwiseAbs().maxCoeff() > 1e6) return;
      // 1/16 px fixed point (cv::fillPoly's shift): the ring's edge lands
      // where it projects, not on the nearest pixel.
      outlines[circle].emplace_back(static_cast<int>(std::lround(16.0 * pixel->x())),
                                    static_cast<int>(std::lround(16.0 * pixel->y())));
    }
  }
  cv::Mat ring(layer->size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(ring, outlines, cv::Scalar(255), cv::LINE_AA, 4);
  for (int row = 0; row < layer->rows; ++row) {
    auto* px = layer->ptr<cv::Vec3f>(row);
    const auto* cover = ring.ptr<std::uint8_t>(row);
    for (int col = 0; col < layer->cols; ++col)
      for (int ch = 0; ch < 3; ++ch)
        px[col][ch] += static_cast<float>(rim.brightness * cover[col] / 255.0);
  }
}

// Each channel's light above full scale, times spill, added to the other two.
void SpillOverFullScale(double spill, cv::Mat* layer) {
  for (int row = 0; row < layer->rows; ++row) {
    auto* px = layer->ptr<cv::Vec3f>(row);
    for (int col = 0; col < layer->cols; ++col) {
      const cv::Vec3f v = px[col];
      for (int ch = 0; ch < 3; ++ch) {
        const double excess = std::max(0.0, static_cast<double>(v[ch]) - 1.0);
        if (excess <= 0.0) continue;
        for (int other = 0; other < 3; ++other)
          if (other != ch) px[col][other] += static_cast<float>(spill * excess);
      }
    }
  }
}

}  // namespace

Eigen::Vector3d NominalLightColourBgr(const std::string& name) {
  if (name == "blue") return {1.0, 0.55, 0.1};
  if (name == "green") return {0.35, 1.0, 0.3};
  if (name == "red") return {0.1, 0.25, 1.0};
  if (name == "cyan") return {1.0, 1.0, 0.2};
  return {1.0, 1.0, 1.0};
}

bool RenderOptions::Validate(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (bit_depth != 8 && bit_depth != 16) return fail("bit_depth: must be 8 or 16");
  if (!water.attenuation_per_m_bgr.allFinite() ||
      (water.attenuation_per_m_bgr.array() < 0).any())
    return fail("water: attenuation must be finite and >= 0");
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(default_diameter_mm)) return fail("default_diameter_mm: must be > 0");
  if (!(default_emission_half_angle_deg > 0.0 &&
        default_emission_half_angle_deg <= 180.0))
    return fail("default_emission_half_angle_deg: must be in (0, 180]");
  if (!positive(power)) return fail("power: must be > 0");
  if (!(std::isfinite(rim.inner_radius_mm) && std::isfinite(rim.outer_radius_mm) &&
        rim.inner_radius_mm >= 0.0 && rim.outer_radius_mm >= 0.0 &&
        rim.outer_radius_mm <= 1e6 &&
        (rim.outer_radius_mm == 0.0 || rim.outer_radius_mm > rim.inner_radius_mm)))
    return fail(
        "rim: radii must be finite, 0 <= inner < outer <= 1e6 mm (outer 0: none)");
  if (!(rim.brightness >= 0.0 && rim.brightness <= 10.0))
    return fail("rim.brightness: must be in [0, 10]");
  if (!(saturation_spill >= 0.0 && saturation_spill <= 1.0))
    return fail("saturation_spill: must be in [0, 1]");
  if (!non_negative(halo_fraction) || !positive(halo_sigma_factor) ||
      !non_negative(psf_sigma_px))
    return fail("halo/psf: must be finite and >= 0");
  // Sizes in pixels become kernel and loop bounds: beyond these no frame is meant.
  if (halo_fraction > 100.0 || halo_sigma_factor > 100.0 || psf_sigma_px > 50.0)
    return fail(
        "halo/psf: halo fraction and sigma factor at most 100, psf sigma at most 50 px");
  if (!non_negative(background) || !non_negative(background_gradient) ||
      !non_negative(read_noise) || !non_negative(shot_noise))
    return fail("background/noise: must be finite and >= 0");
  if (surface) {
    if (!surface->up_in_station.allFinite() || surface->up_in_station.norm() < 1e-9)
      return fail("surface.up_in_station: must be a finite non-zero vector");
    if (!std::isfinite(surface->height_above_station_mm) ||
        !non_negative(surface->reflectance) || !non_negative(surface->ripple_px))
      return fail("surface: height, reflectance and ripple must be finite (>= 0)");
    if (std::abs(surface->height_above_station_mm) > 1e6 || surface->reflectance > 1.0 ||
        surface->ripple_px > 100.0)
      return fail(
          "surface: height within 1 km, reflectance at most 1, ripple at most 100 px");
  }
  if (random_lamps < 0 || random_lamps > 1000)
    return fail("random_lamps: must be in [0, 1000]");
  for (const auto& l : lamps)
    if (!l.pixel.allFinite() || !positive(l.radius_px) || !non_negative(l.brightness) ||
        l.radius_px > 1000.0 || l.pixel.cwiseAbs().maxCoeff() > 1e6)
      return fail(
          "lamps: pixel, radius and brightness must be finite and positive (radius at "
          "most 1000 px)");
  if (supersample < 1 || supersample > 16) return fail("supersample: must be in [1, 16]");
  std::string why;
  if (!deformation.Validate(&why)) return fail("deformation." + why);
  return true;
}

bool LightsSeparable(const std::vector<RenderedLight>& lights, double min_gap_px) {
  for (std::size_t i = 0; i < lights.size(); ++i)
    for (std::size_t j = i + 1; j < lights.size(); ++j) {
      if (!lights[i].visible() || !lights[j].visible()) continue;
      if ((lights[i].pixel - lights[j].pixel).norm() <
          lights[i].radius_px + lights[j].radius_px + min_gap_px)
        return false;
    }
  return true;
}

RenderedFrame RenderStation(const CameraModel& camera, const Layout& layout,
                            const Rigid3d& cam_from_station, const RenderOptions& o,
                            std::string* error) {
  RenderedFrame frame;
  std::string why;
  if (!camera.Validate(&why)) {
    if (error) *error = "camera: " + why;
    return frame;
  }
  if (!o.Validate(&why)) {
    if (error) *error = "render options: " + why;
    return frame;
  }
  if (layout.landmarks.empty() || !cam_from_station.rotation.allFinite() ||
      !cam_from_station.translation.allFinite()) {
    if (error) *error = "layout is empty or the pose is not finite";
    return frame;
  }
  std::mt19937_64 rng(DeriveSeed(o.seed, 0x72656e646572ULL));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  cv::Mat layer(camera.height_px, camera.width_px, CV_32FC3, cv::Scalar::all(0));
  // The lights' disks, already through the PSF (DrawEmitter).
  cv::Mat sharp(layer.size(), CV_32FC3, cv::Scalar::all(0));
  const Eigen::Vector3d facing_in_station = -Eigen::Vector3d::UnitZ();

  // One light (or its reflection) at a station-frame position and facing.
  auto add_light = [&](const Landmark& l, const Eigen::Vector3d& position,
                       const Eigen::Vector3d& facing, double gain, double jitter_px) {
    RenderedLight out;
    out.id = l.id;
    const Eigen::Vector3d p_cam = cam_from_station * position;
    out.range_mm = p_cam.norm();
    out.in_front = p_cam.z() > 1.0;
    if (!out.in_front) return out;
    const auto pixel = Project(camera, p_cam);
    if (!pixel) {
      out.in_front = false;
      return out;
    }
    // One draw per statement: argument order is unspecified (gcc and clang
    // differ), and a seed must give one frame.
    const double du = normal(rng);
    const double dv = normal(rng);
    out.pixel = *pixel + jitter_px * Eigen::Vector2d(du, dv);
    out.in_image = out.pixel.x() >= -0.5 && out.pixel.y() >= -0.5 &&
                   out.pixel.x() <= camera.width_px - 0.5 &&
                   out.pixel.y() <= camera.height_px - 0.5;
    const double diameter = l.diameter_mm > 0.0 ? l.diameter_mm : o.default_diameter_mm;
    out.radius_px = 0.5 * diameter * camera.fx_px / p_cam.z();
    const double half_angle =
        (l.emission_half_angle_deg > 0.0 ? l.emission_half_angle_deg
                                         : o.default_emission_half_angle_deg) *
        M_PI / 180.0;
    const Eigen::Vector3d to_camera_cam = -p_cam.normalized();
    const Eigen::Vector3d facing_cam = cam_from_station.rotation * facing;
    const double off_axis =
        std::acos(std::clamp(facing_cam.dot(to_camera_cam), -1.0, 1.0));
    out.emitting_towards_camera = off_axis < half_angle;
    if (!out.emitting_towards_camera) return out;
    const double emission = std::cos(0.5 * M_PI * off_axis / half_angle);
    const double range_m = out.range_mm * 1e-3;
    const Eigen::Vector3d colour =
        NominalLightColourBgr(l.colour.empty() ? o.default_colour : l.colour);
    Emitter e;
    e.pixel = out.pixel;
    e.radius_px = out.radius_px;
    for (int ch = 0; ch < 3; ++ch)
      e.surface_bgr[ch] = gain * o.power * emission * colour[ch] *
                          std::exp(-o.water.attenuation_per_m_bgr[ch] * range_m);
    out.peak = e.surface_bgr.maxCoeff();
    e.halo_flux_fraction = o.halo_fraction + o.water.halo_gain_per_m * range_m;
    e.halo_sigma_px = o.halo_sigma_factor * std::max(out.radius_px, 1.0) +
                      camera.fx_px * o.water.scatter_mrad_per_m * 1e-3 * range_m;
    DrawEmitter(e, o.supersample, o.psf_sigma_px, &layer, &sharp);
    return out;
  };

  DrawRim(camera, cam_from_station, o.rim, &layer);
  for (const auto& l : layout.landmarks)
    frame.lights.push_back(
        add_light(l, l.position_in_station_mm, facing_in_station, 1.0, 0.0));
  if (o.surface) {
    const Eigen::Vector3d up = o.surface->up_in_station.normalized();
    const double h = o.surface->height_above_station_mm;
    for (const auto& l : layout.landmarks) {
      const Eigen::Vector3d& p = l.position_in_station_mm;
      const Eigen::Vector3d mirrored = p - 2.0 * (p.dot(up) - h) * up;
      const Eigen::Vector3d facing =
          facing_in_station - 2.0 * facing_in_station.dot(up) * up;
      frame.reflections.push_back(
          add_light(l, mirrored, facing, o.surface->reflectance, o.surface->ripple_px));
    }
  }
  frame.lamps = o.lamps;
  for (int i = 0; i < o.random_lamps; ++i) {
    ExtraLamp lamp;
    const double u = uniform(rng) * camera.width_px;  // one draw per statement
    const double v = uniform(rng) * camera.height_px;
    lamp.pixel = Eigen::Vector2d(u, v);
    lamp.radius_px = 1.5 + 6.5 * uniform(rng);
    lamp.brightness = 0.3 + 0.7 * uniform(rng);
    frame.lamps.push_back(lamp);
  }
  for (const auto& lamp : frame.lamps) {
    Emitter e;
    e.pixel = lamp.pixel;
    e.radius_px = lamp.radius_px;
    e.surface_bgr = lamp.brightness * Eigen::Vector3d(0.7, 0.9, 1.0);  // warm white
    e.halo_flux_fraction = o.halo_fraction;
    e.halo_sigma_px = o.halo_sigma_factor * std::max(lamp.radius_px, 1.0);
    DrawEmitter(e, o.supersample, o.psf_sigma_px, &layer, &sharp);
  }
  if (o.psf_sigma_px > 0.0) {
    cv::GaussianBlur(layer, layer, cv::Size(0, 0), o.psf_sigma_px);
    layer += sharp;
  }

  // Background: water lit from above, brighter at the top of the image and
  // towards the centre, tinted by the water.
  const cv::Vec3f tint(1.0f, 0.9f, 0.45f);
  const double w = camera.width_px, h = camera.height_px;
  for (int row = 0; row < layer.rows; ++row) {
    auto* px = layer.ptr<cv::Vec3f>(row);
    for (int col = 0; col < layer.cols; ++col) {
      const double radial = std::hypot((col - 0.5 * w) / w, (row - 0.5 * h) / h);
      const double level =
          o.background * (1.0 + o.background_gradient / std::max(o.background, 1e-9) *
                                    (0.5 - row / h - radial));
      for (int ch = 0; ch < 3; ++ch)
        px[col][ch] += static_cast<float>(std::max(0.0, level) * tint[ch]);
    }
  }
  if (o.saturation_spill > 0.0) SpillOverFullScale(o.saturation_spill, &layer);
  // Sensor noise, from the seeded stream (cv::RNG seeded from it keeps the
  // per-pixel draws fast and deterministic).
  cv::RNG cv_rng(rng());
  cv::Mat noise(layer.size(), CV_32FC3);
  cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  for (int row = 0; row < layer.rows; ++row) {
    auto* px = layer.ptr<cv::Vec3f>(row);
    const auto* n = noise.ptr<cv::Vec3f>(row);
    for (int col = 0; col < layer.cols; ++col)
      for (int ch = 0; ch < 3; ++ch) {
        const double s = std::min<double>(px[col][ch], 1.0);
        const double sigma =
            std::sqrt(o.read_noise * o.read_noise + o.shot_noise * o.shot_noise * s);
        px[col][ch] = static_cast<float>(std::clamp(s + sigma * n[col][ch], 0.0, 1.0));
      }
  }
  if (!o.colour) cv::cvtColor(layer, layer, cv::COLOR_BGR2GRAY);
  ApplyDeformation(o.deformation, &layer);
  const double full_scale = o.bit_depth == 8 ? 255.0 : 65535.0;
  layer.convertTo(frame.image, o.bit_depth == 8 ? CV_8U : CV_16U,
                  full_scale);  // saturates
  return frame;
}

}  // namespace dockbench::render
