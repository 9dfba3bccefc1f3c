// The rendered marker run. The table is shaded once per camera (it does not change); for each
// position only the pixels near the marker's image are cast again, with the marker in the world,
// so every image equals a full render of the table and the marker (the lamp casts no shadows
// and the marker lights nothing) at a fraction of its cost. Then blur and the sensor per image.
#include "synth/marker_run.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "synth/scene_spec.hpp"
#include "synth/shapes.hpp"

namespace synth {
namespace {

constexpr int kMarkerId = 1;

// Radiance (DN) along `ray`: the marker's even brightness, the table lit as RenderScene's
// ambient layer (room light and lamp, Lambertian), or the background where nothing is hit.
double Radiance(const World& world, const Ray& ray, const MarkerRunOptions& options) {
  const ImagingOptions& im = options.imaging;
  const auto hit = world.Intersect(ray);
  if (!hit) return im.background;
  if (hit->object_id == kMarkerId) return options.marker_radiance;
  const Material& m = world.primitives()[hit->primitive].material;
  const Eigen::Vector3d to_lamp = (im.lamp_position - hit->point).normalized();
  return m.albedo * (im.ambient + im.lamp * std::max(0.0, hit->normal.dot(to_lamp)));
}

// The mean radiance over pixel (x, y), from S x S rays.
double PixelRadiance(const PinholeCamera& camera, const World& world, int x, int y, int samples,
                     const MarkerRunOptions& options) {
  double sum = 0.0;
  for (int sy = 0; sy < samples; ++sy) {
    for (int sx = 0; sx < samples; ++sx) {
      sum += Radiance(
          world, camera.PixelRay(x + (sx + 0.5) / samples - 0.5, y + (sy + 0.5) / samples - 0.5),
          options);
    }
  }
  return sum / (samples * samples);
}

cv::Mat1f ShadeTable(const PinholeCamera& camera, const World& table,
                     const MarkerRunOptions& options) {
  cv::Mat1f layer(camera.height, camera.width);
  const int samples = std::max(1, options.imaging.supersample);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      layer(y, x) = static_cast<float>(PixelRadiance(camera, table, x, y, samples, options));
    }
  }
  return layer;
}

// The pixels whose rays may meet the marker: around the centre's pixel, the marker's image
// radius (f r / (depth - r), doubled for lens distortion and the oblique view) and the blur.
cv::Rect MarkerWindow(const PinholeCamera& camera, const Eigen::Vector3d& centre, double radius,
                      double blur) {
  const Eigen::Vector3d in_camera = camera.camera_from_world * (centre - camera.centre);
  const auto pixel = camera.Project(centre);
  if (!pixel || in_camera.z() <= radius) return {};
  const double image_radius = camera.K(0, 0) * radius / (in_camera.z() - radius);
  const int half = static_cast<int>(std::ceil(2.0 * image_radius + 3.0 * blur + 2.0));
  const cv::Rect window(static_cast<int>(std::lround(pixel->x())) - half,
                        static_cast<int>(std::lround(pixel->y())) - half, 2 * half + 1,
                        2 * half + 1);
  return window & cv::Rect(0, 0, camera.width, camera.height);
}

std::uint64_t Stream(std::uint64_t seed, std::uint64_t position, int camera) {
  std::uint64_t z =
      seed * 0x9E3779B97F4A7C15ull + (2 * position + camera + 1) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Median(std::vector<float> values) {
  const std::size_t n = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + n, values.end());
  return values[n];
}

// The background under the spot, b(x, y) = a + b_x x + b_y y: a least-squares plane through the
// pixels of the window's border, so that smooth shading (a linear trend) does not pull the
// centroid toward the brighter side as a constant background would.
struct BackgroundPlane {
  Eigen::Vector3d coefficients = Eigen::Vector3d::Zero();
  double At(double x, double y) const { return coefficients.dot(Eigen::Vector3d(1.0, x, y)); }
};

BackgroundPlane FitBorderPlane(const cv::Mat1b& image, const cv::Rect& window) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  const auto add = [&](int x, int y) {
    const Eigen::Vector3d row(1.0, x, y);
    normal += row * row.transpose();
    right += row * image(y, x);
  };
  const int x1 = window.x + window.width - 1, y1 = window.y + window.height - 1;
  for (int x = window.x; x <= x1; ++x) add(x, window.y), add(x, y1);
  for (int y = window.y + 1; y < y1; ++y) add(window.x, y), add(x1, y);
  return {normal.ldlt().solve(right)};
}

}  // namespace

stereo::Expected<void> MarkerRunOptions::Validate() const {
  for (int axis = 0; axis < 3; ++axis) {
    if (grid_count[axis] < 1 || grid_count[axis] > 50) {
      return stereo::Unexpected("the marker grid needs 1 to 50 positions per axis");
    }
    if (!(grid_max[axis] >= grid_min[axis]) || !std::isfinite(grid_max[axis] - grid_min[axis])) {
      return stereo::Unexpected("the marker grid's maximum is below its minimum");
    }
  }
  if (!(marker_radius > 0.0 && marker_radius <= 0.05)) {
    return stereo::Unexpected("the marker radius must be in (0, 0.05] metres");
  }
  if (!(marker_radiance > 0.0 && marker_radiance <= 255.0)) {
    return stereo::Unexpected("the marker radiance must be in (0, 255] DN");
  }
  if (marker_supersample < 1 || marker_supersample > 16) {
    return stereo::Unexpected("the marker supersample must be 1..16");
  }
  if (grid_min.z() - marker_radius <= table_z) {
    return stereo::Unexpected(
        "the marker grid reaches into the table: its lowest centre must be "
        "more than a marker radius above it");
  }
  return {};
}

stereo::Expected<MarkerRun> RenderMarkerRun(const MarkerRunOptions& options, std::uint64_t seed,
                                            bool keep_images) {
  if (auto valid = options.Validate(); !valid) return valid.error();
  const Rig rig = MakeRig(options.rig, options.table_z);
  SceneSpec empty;
  empty.table_z = options.table_z;
  empty.table_albedo = options.table_albedo;
  const World table = BuildWorld(empty);
  const ImagingOptions& im = options.imaging;

  MarkerRun run;
  run.width = options.rig.width;
  run.height = options.rig.height;
  run.left = rig.left.Model();
  run.right = rig.right.Model();
  const PinholeCamera* cameras[2] = {&rig.left, &rig.right};
  const cv::Mat1f backgrounds[2] = {ShadeTable(rig.left, table, options),
                                    ShadeTable(rig.right, table, options)};
  const auto& n = options.grid_count;
  const auto step = [&](int axis) {
    return n[axis] > 1 ? (options.grid_max[axis] - options.grid_min[axis]) / (n[axis] - 1) : 0.0;
  };
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        MarkerPosition position;
        position.point_in_world =
            options.grid_min + Eigen::Vector3d(i * step(0), j * step(1), k * step(2));
        World world = table;
        world.Add(
            MakeSphere(kMarkerId, position.point_in_world, options.marker_radius, Material{}));
        for (int c = 0; c < 2; ++c) {
          const PinholeCamera& camera = *cameras[c];
          cv::Mat1f signal = backgrounds[c].clone();
          const cv::Rect window = MarkerWindow(camera, position.point_in_world,
                                               options.marker_radius, im.defocus_sigma);
          for (int y = window.y; y < window.y + window.height; ++y) {
            for (int x = window.x; x < window.x + window.width; ++x) {
              signal(y, x) = static_cast<float>(
                  PixelRadiance(camera, world, x, y, options.marker_supersample, options));
            }
          }
          if (im.defocus_sigma > 0.0) {
            cv::GaussianBlur(signal, signal, cv::Size(0, 0), im.defocus_sigma);
          }
          cv::RNG rng(Stream(seed, run.positions.size(), c));
          cv::Mat1b image = Expose(signal, im, rng);
          (c ? position.right_truth : position.left_truth) =
              camera.Project(position.point_in_world);
          (c ? position.right : position.left) = DetectMarker(image);
          if (keep_images) (c ? position.right_image : position.left_image) = image;
        }
        run.positions.push_back(std::move(position));
      }
    }
  }
  return run;
}

stereo::Expected<Eigen::Vector2d> DetectMarker(const cv::Mat1b& image, double min_contrast) {
  if (image.empty()) return stereo::Unexpected("no marker: the image is empty");
  cv::Mat1f smooth;
  image.convertTo(smooth, CV_32F);
  cv::blur(smooth, smooth, cv::Size(3, 3));
  double peak = 0.0;
  cv::Point at;
  cv::minMaxLoc(smooth, nullptr, &peak, nullptr, &at);
  const double median = Median(std::vector<float>(smooth.begin(), smooth.end()));
  const auto no_marker = [&](double contrast) {
    return stereo::Unexpected("no marker: the brightest spot is " +
                              std::to_string(static_cast<int>(std::lround(contrast))) +
                              " DN above its background (" +
                              std::to_string(static_cast<int>(min_contrast)) + " needed)");
  };
  if (peak - median < min_contrast) return no_marker(peak - median);
  // The spot's extent: the connected pixels above halfway from the median to the peak.
  cv::Mat1b above = smooth > static_cast<float>(0.5 * (peak + median));
  cv::Rect extent;
  cv::floodFill(above, at, cv::Scalar(128), &extent, cv::Scalar(0), cv::Scalar(0),
                4 | cv::FLOODFILL_FIXED_RANGE);
  // The margin takes in the spot's flanks: the half-maximum extent of a Gaussian spot is 2.4
  // sigma wide, and the margin adds at least 2 sigma on each side.
  const int margin = std::max(4, (std::max(extent.width, extent.height) + 1) / 2);
  const cv::Rect window(extent.x - margin, extent.y - margin, extent.width + 2 * margin,
                        extent.height + 2 * margin);
  if ((window & cv::Rect(0, 0, image.cols, image.rows)) != window) {
    return stereo::Unexpected("the marker's spot at (" + std::to_string(at.x) + ", " +
                              std::to_string(at.y) + ") reaches the image border");
  }
  const BackgroundPlane background = FitBorderPlane(image, window);
  if (peak - background.At(at.x, at.y) < min_contrast) {
    return no_marker(peak - background.At(at.x, at.y));
  }
  double sum = 0.0, sum_x = 0.0, sum_y = 0.0;
  for (int y = window.y; y < window.y + window.height; ++y) {
    for (int x = window.x; x < window.x + window.width; ++x) {
      const double w = image(y, x) - background.At(x, y);
      sum += w;
      sum_x += w * x;
      sum_y += w * y;
    }
  }
  return Eigen::Vector2d(sum_x / sum, sum_y / sum);
}

}  // namespace synth
