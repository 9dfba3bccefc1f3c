// The renderer: per camera, one supersampled ray-casting pass accumulates three linear
// radiance layers (ambient light, projector stripes, and one per laser frame); every image of
// the scene is a combination of those layers, blurred, with its own noise, quantised to 8 bits.
#include "synth/render.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace synth {
namespace {

// Where each laser frame's pointer ray first hits.
struct Spot {
  bool hit = false;
  int object = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

struct Layers {
  cv::Mat1f ambient;
  cv::Mat1f stripes;
  std::vector<cv::Mat1f> laser;
};

double BlinnPhong(const Eigen::Vector3d& normal, const Eigen::Vector3d& to_light,
                  const Eigen::Vector3d& to_eye, double shininess) {
  const Eigen::Vector3d half = (to_light + to_eye).normalized();
  const double c = normal.dot(half);
  return c > 0.0 ? std::pow(c, shininess) : 0.0;
}

Layers ShadeCamera(const PinholeCamera& camera, const World& world,
                   const StripeProjector& projector, const std::vector<Spot>& spots,
                   const ImagingOptions& im) {
  Layers layers;
  layers.ambient = cv::Mat1f(camera.height, camera.width, 0.0f);
  layers.stripes = cv::Mat1f(camera.height, camera.width, 0.0f);
  for (std::size_t f = 0; f < spots.size(); ++f) {
    layers.laser.emplace_back(camera.height, camera.width, 0.0f);
  }
  const int n = std::max(1, im.supersample);
  const double weight = 1.0 / (n * n);
  const double spot_cutoff2 = 16.0 * im.laser_sigma * im.laser_sigma;
  const double inv_two_spot2 = 1.0 / (2.0 * im.laser_sigma * im.laser_sigma);
  for (int y = 0; y < camera.height; ++y) {
    float* ambient_row = layers.ambient[y];
    float* stripe_row = layers.stripes[y];
    for (int x = 0; x < camera.width; ++x) {
      double ambient = 0.0, stripes = 0.0;
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          const Ray ray = camera.PixelRay(x + (sx + 0.5) / n - 0.5, y + (sy + 0.5) / n - 0.5);
          const auto hit = world.Intersect(ray);
          if (!hit) {
            ambient += im.background;
            continue;
          }
          const Material& m = world.primitives()[hit->primitive].material;
          const Eigen::Vector3d& p = hit->point;
          const Eigen::Vector3d& normal = hit->normal;
          const Eigen::Vector3d to_eye = -ray.direction;
          // Room light and lamp (the lamp casts no shadows: it is large and far).
          const Eigen::Vector3d to_lamp = (im.lamp_position - p).normalized();
          const double lamp_cos = std::max(0.0, normal.dot(to_lamp));
          ambient += m.albedo * (im.ambient + im.lamp * lamp_cos);
          if (im.specular && m.specular > 0.0 && lamp_cos > 0.0) {
            ambient += m.specular * im.lamp * BlinnPhong(normal, to_lamp, to_eye, m.shininess);
          }
          // Projector: stripe profile, incidence, 1/r^2 and shadow.
          const Eigen::Vector3d to_projector = projector.centre() - p;
          const double distance2 = to_projector.squaredNorm();
          const Eigen::Vector3d to_projector_unit = to_projector / std::sqrt(distance2);
          const double cos_incidence = normal.dot(to_projector_unit);
          if (cos_incidence > 0.0) {
            const double profile = projector.Profile(p);
            if (profile > 1e-3 && !world.Occluded(p, projector.centre())) {
              const double irradiance = im.projector * profile / distance2;
              stripes += m.albedo * irradiance * cos_incidence;
              if (im.specular && m.specular > 0.0) {
                stripes += m.specular * irradiance *
                           BlinnPhong(normal, to_projector_unit, to_eye, m.shininess);
              }
            }
          }
          // Laser spots: a Gaussian on the surface the pointer ray hit.
          for (std::size_t f = 0; f < spots.size(); ++f) {
            if (!spots[f].hit || spots[f].object != hit->object_id) continue;
            const double d2 = (p - spots[f].point).squaredNorm();
            if (d2 > spot_cutoff2) continue;
            layers.laser[f](y, x) +=
                static_cast<float>(weight * im.laser * m.albedo * std::exp(-d2 * inv_two_spot2));
          }
        }
      }
      ambient_row[x] = static_cast<float>(ambient * weight);
      stripe_row[x] = static_cast<float>(stripes * weight);
    }
  }
  if (im.defocus_sigma > 0.0) {
    const cv::Size auto_size(0, 0);
    cv::GaussianBlur(layers.ambient, layers.ambient, auto_size, im.defocus_sigma);
    cv::GaussianBlur(layers.stripes, layers.stripes, auto_size, im.defocus_sigma);
    for (cv::Mat1f& laser : layers.laser) {
      cv::GaussianBlur(laser, laser, auto_size, im.defocus_sigma);
    }
  }
  return layers;
}

}  // namespace

cv::Mat1b Expose(const cv::Mat1f& signal, const ImagingOptions& im, cv::RNG& rng) {
  cv::Mat1f noise(signal.size());
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat1b out(signal.size());
  const float read2 = static_cast<float>(im.noise_sigma * im.noise_sigma);
  const float shot = static_cast<float>(im.shot_gain);
  for (int y = 0; y < signal.rows; ++y) {
    const float* s = signal[y];
    const float* z = noise[y];
    std::uint8_t* o = out[y];
    for (int x = 0; x < signal.cols; ++x) {
      const float v = s[x] + std::sqrt(read2 + shot * std::max(s[x], 0.0f)) * z[x];
      o[x] = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  return out;
}

namespace {

// A colour laser frame: warm room light, a red spot; each channel with its own noise.
cv::Mat3b ExposeColour(const cv::Mat1f& ambient, const cv::Mat1f* spot, const ImagingOptions& im,
                       cv::RNG& rng) {
  static constexpr float kLight[3] = {0.90f, 0.97f, 1.0f};  // B, G, R
  static constexpr float kSpot[3] = {0.08f, 0.12f, 1.0f};
  std::vector<cv::Mat> channels;
  for (int c = 0; c < 3; ++c) {
    cv::Mat1f signal = ambient * kLight[c];
    if (spot != nullptr) signal += *spot * kSpot[c];
    channels.push_back(Expose(signal, im, rng));
  }
  cv::Mat3b out;
  cv::merge(channels, out);
  return out;
}

cv::Mat ExposeLaser(const cv::Mat1f& ambient, const cv::Mat1f* spot, const ImagingOptions& im,
                    cv::RNG& rng) {
  if (im.laser_color) return ExposeColour(ambient, spot, im, rng);
  cv::Mat1f signal = ambient.clone();
  if (spot != nullptr) signal += *spot;
  return Expose(signal, im, rng);
}

// The spot's pixel in `camera`, when the camera sees the point the pointer hit.
std::optional<Eigen::Vector2d> SpotPixel(const PinholeCamera& camera, const World& world,
                                         const Eigen::Vector3d& point) {
  const auto pixel = camera.Project(point);
  if (!pixel || pixel->x() < -0.5 || pixel->y() < -0.5 || pixel->x() > camera.width - 0.5 ||
      pixel->y() > camera.height - 0.5) {
    return std::nullopt;
  }
  const auto hit = world.Intersect(camera.PixelRay(pixel->x(), pixel->y()));
  if (!hit || (hit->point - point).norm() > 1e-3) return std::nullopt;
  return pixel;
}

std::uint64_t Mix(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + stream * 0xBF58476D1CE4E5B9ull + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

RenderedScene RenderScene(const SceneSpec& spec, const RenderOptions& options) {
  const Rig rig = MakeRig(options.rig, spec.table_z);
  const StripeProjector projector(rig.projector_centre, rig.projector_from_world,
                                  options.projector);
  const World world = BuildWorld(spec);
  const ImagingOptions& im = options.imaging;

  RenderedScene out;
  out.projector_centre = projector.centre();
  for (int k = 0; k < projector.count(); ++k) out.stripe_planes.push_back(projector.plane(k));

  std::vector<Spot> spots;
  for (const LaserTarget& target : spec.laser) {
    Spot spot;
    const Ray ray{spec.head, (target.aim - spec.head).normalized()};
    if (const auto hit = world.Intersect(ray)) {
      spot.hit = true;
      spot.object = hit->object_id;
      spot.point = hit->point;
    }
    spots.push_back(spot);
  }

  stereo::Scene& scene = out.scene;
  scene.width = options.rig.width;
  scene.height = options.rig.height;
  scene.left = rig.left.Model();
  scene.right = rig.right.Model();
  scene.table_z = spec.table_z;
  scene.ambient = stereo::StereoImages{};
  scene.laser.resize(spec.laser.size());
  for (std::size_t f = 0; f < spec.laser.size(); ++f) scene.laser[f].t = spec.laser[f].t;

  // Lighting jitter of the laser frames: one gain per frame and camera, off and on apart.
  cv::RNG jitter(Mix(spec.seed, 7));
  for (int camera_index = 0; camera_index < 2; ++camera_index) {
    const PinholeCamera& camera = camera_index == 0 ? rig.left : rig.right;
    const Layers layers = ShadeCamera(camera, world, projector, spots, im);
    cv::RNG rng(Mix(spec.seed, 100 + camera_index));
    auto pick = [camera_index](stereo::StereoImages& images) -> cv::Mat& {
      return camera_index == 0 ? images.left : images.right;
    };
    pick(*scene.ambient) = Expose(layers.ambient, im, rng);
    pick(scene.stripes) = Expose(layers.ambient + layers.stripes, im, rng);
    for (std::size_t f = 0; f < spots.size(); ++f) {
      const double g_off = jitter.uniform(-im.gain_jitter, im.gain_jitter);
      const double g_on = jitter.uniform(-im.gain_jitter, im.gain_jitter);
      const cv::Mat1f off = layers.ambient * (1.0 + g_off);
      const cv::Mat1f on = layers.ambient * (1.0 + g_on);
      pick(scene.laser[f].pointer_off) = ExposeLaser(off, nullptr, im, rng);
      pick(scene.laser[f].pointer_on) = ExposeLaser(on, &layers.laser[f], im, rng);
    }
    const auto crossings = FindStripeCrossings(camera, world, projector);
    auto segments =
        LinkCrossings(crossings, options.linking,
                      camera_index == 0 ? 0 : static_cast<int>(out.segments_left.size()));
    (camera_index == 0 ? out.segments_left : out.segments_right) = std::move(segments);
  }

  stereo::SceneTruth& truth = out.truth;
  truth.objects = TruthObjects(spec);
  for (std::size_t f = 0; f < spots.size(); ++f) {
    stereo::TruthLaser laser;
    laser.t = spec.laser[f].t;
    if (spots[f].hit) {
      laser.point = spots[f].point;
      laser.object = spots[f].object;
      laser.left = SpotPixel(rig.left, world, spots[f].point);
      laser.right = SpotPixel(rig.right, world, spots[f].point);
    }
    truth.laser.push_back(laser);
  }
  // truth.json keeps x to 1e-4 px: far below any extractor's error, and a third of the text.
  auto rounded = [](stereo::TruthSegment segment) {
    for (double& x : segment.x) x = std::round(x * 1e4) / 1e4;
    return segment;
  };
  for (const SegmentWithPoints& s : out.segments_left) {
    truth.segments_left.push_back(rounded(s.segment));
  }
  for (const SegmentWithPoints& s : out.segments_right) {
    truth.segments_right.push_back(rounded(s.segment));
  }
  truth.pairs = TruePairs(out.segments_left, out.segments_right, projector);
  return out;
}

}  // namespace synth
