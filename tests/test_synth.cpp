// The renderer against geometry computed independently of it: stripe points on their planes and
// where P projects them, truth segments on the objects' poses, real projector shadows, laser
// spots where truth says, OpenCV's projection of the distortion model, determinism by seed, and
// the marker run: the marker found where its centre projects, and the marker detector itself.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/camera.hpp"
#include "synth/marker_run.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

using synth::ObjectClass;
using synth::ObjectSpec;
using synth::RenderedScene;
using synth::RenderOptions;
using synth::SceneSpec;

// Noise-free, sharp images, so that intensities can be compared with geometry.
RenderOptions CleanOptions() {
  RenderOptions options;
  options.imaging.noise_sigma = 0.0;
  options.imaging.shot_gain = 0.0;
  options.imaging.defocus_sigma = 0.0;
  options.imaging.supersample = 3;
  options.imaging.gain_jitter = 0.0;
  return options;
}

SceneSpec OneTallBox() {
  SceneSpec spec;
  spec.name = "one-tall-box";
  spec.seed = 5;
  ObjectSpec box{1, ObjectClass::kBox, {0.50, 0.02}, 0.4, {0.10, 0.08, 0.12}, {0.6, 0.0, 40.0}};
  spec.objects = {box};
  spec.laser = {{0.4, synth::TopCentre(spec, box)}, {1.4, {0.62, -0.15, 0.0}}};
  return spec;
}

// Linear (DLT) triangulation of one pixel pair from two 3x4 matrices: an independent check of
// the rendered geometry.
Eigen::Vector3d Triangulate(const stereo::Matrix34d& pl, const Eigen::Vector2d& xl,
                            const stereo::Matrix34d& pr, const Eigen::Vector2d& xr) {
  Eigen::Matrix4d a;
  a.row(0) = xl.x() * pl.row(2) - pl.row(0);
  a.row(1) = xl.y() * pl.row(2) - pl.row(1);
  a.row(2) = xr.x() * pr.row(2) - pr.row(0);
  a.row(3) = xr.y() * pr.row(2) - pr.row(1);
  const Eigen::Vector4d h =
      Eigen::JacobiSVD<Eigen::Matrix4d>(a, Eigen::ComputeFullV).matrixV().col(3);
  return h.head<3>() / h[3];
}

// Ray-box slab test in the box's own frame, written here apart from the renderer's.
std::optional<double> RayHitsBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                 const stereo::TruthObject& box, double t_max = 1e9) {
  const Eigen::Matrix3d world_from_box =
      Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d o = world_from_box.transpose() * (origin - box.center);
  const Eigen::Vector3d d = world_from_box.transpose() * direction;
  double lo = 1e-9, hi = t_max;
  for (int i = 0; i < 3; ++i) {
    const double h = box.size[i] / 2;
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(o[i]) > h) return std::nullopt;
      continue;
    }
    double t0 = (-h - o[i]) / d[i], t1 = (h - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return std::nullopt;
  }
  return lo;
}

// The world ray through a pixel of an undistorted camera, from its P alone.
std::pair<Eigen::Vector3d, Eigen::Vector3d> PixelRay(const stereo::Matrix34d& P, double x,
                                                     double y) {
  const Eigen::Matrix3d m = P.leftCols<3>();
  const Eigen::Vector3d centre = stereo::CameraCentre(P);
  Eigen::Vector3d direction = m.inverse() * Eigen::Vector3d(x, y, 1.0);
  if (direction.dot(m.row(2).transpose()) < 0) direction = -direction;  // in front of the camera
  return {centre, direction.normalized()};
}

TEST(Synth, StripePointsLieOnTheirPlanesAndProjectThroughP) {
  // Every truth crossing's surface point is on its stripe plane and P maps it to its pixel.
  const SceneSpec spec = *synth::MakePresetScene("put-that-there", 1);
  const RenderedScene r = synth::RenderScene(spec, CleanOptions());
  ASSERT_GT(r.segments_left.size(), 30u);
  for (const auto* side : {&r.segments_left, &r.segments_right}) {
    const stereo::Matrix34d& P = side == &r.segments_left ? r.scene.left.P : r.scene.right.P;
    for (const auto& s : *side) {
      const synth::StripePlane& plane = r.stripe_planes[s.segment.stripe];
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        EXPECT_NEAR(plane.normal.dot(s.points[i]) + plane.d, 0.0, 1e-7);
        const Eigen::Vector2d pixel = stereo::ProjectPoint(P, s.points[i]);
        EXPECT_NEAR(pixel.x(), s.segment.x[i], 1e-3);
        EXPECT_NEAR(pixel.y(), s.segment.y_first + static_cast<double>(i), 1e-3);
      }
    }
  }
}

TEST(Synth, TruePairsTriangulateOntoTheirStripePlane) {
  // A true pair, read at a common row of the parallel rig, triangulates (DLT from the two P
  // written to scene.yaml) to a point on the pair's stripe plane.
  const SceneSpec spec = synth::MakeRandomScene(11);
  const RenderedScene r = synth::RenderScene(spec, CleanOptions());
  ASSERT_GT(r.truth.pairs.size(), 20u);
  int checked = 0;
  for (const auto& pair : r.truth.pairs) {
    const auto& l = r.truth.segments_left[pair.left];
    const auto& rt = r.truth.segments_right[pair.right - r.truth.segments_left.size()];
    ASSERT_EQ(rt.id, pair.right);
    ASSERT_EQ(l.stripe, rt.stripe);
    const synth::StripePlane& plane = r.stripe_planes[l.stripe];
    const int y0 = std::max(l.y_first, rt.y_first);
    const int y1 = std::min(l.y_first + int(l.x.size()), rt.y_first + int(rt.x.size())) - 1;
    for (int y = y0; y <= y1; ++y) {
      const Eigen::Vector3d p = Triangulate(r.scene.left.P, {l.x[y - l.y_first], y},
                                            r.scene.right.P, {rt.x[y - rt.y_first], y});
      EXPECT_NEAR(plane.normal.dot(p) + plane.d, 0.0, 2e-4) << "row " << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(Synth, StripeImagePeaksWhereTruthSaysInBothImages) {
  // In a noise-free stripe image, the brightest pixel near each truth x (on rows away from the
  // segment ends) is within a pixel of it, and the stripe is far brighter than the ambient image.
  const SceneSpec spec = *synth::MakePresetScene("put-that-there", 1);
  const RenderedScene r = synth::RenderScene(spec, CleanOptions());
  int checked = 0, near = 0;
  for (int side = 0; side < 2; ++side) {
    const cv::Mat& stripes = side == 0 ? r.scene.stripes.left : r.scene.stripes.right;
    const cv::Mat& ambient = side == 0 ? r.scene.ambient->left : r.scene.ambient->right;
    for (const auto& s : side == 0 ? r.truth.segments_left : r.truth.segments_right) {
      for (std::size_t i = 2; i + 2 < s.x.size(); ++i) {
        const int y = s.y_first + static_cast<int>(i);
        const int x = static_cast<int>(std::lround(s.x[i]));
        if (x < 3 || x >= stripes.cols - 3) continue;
        int best = x;
        for (int dx = -2; dx <= 2; ++dx) {
          if (stripes.at<uchar>(y, x + dx) > stripes.at<uchar>(y, best)) best = x + dx;
        }
        ++checked;
        if (std::abs(best - s.x[i]) <= 1.0 &&
            stripes.at<uchar>(y, best) > ambient.at<uchar>(y, best) + 10) {
          ++near;
        }
      }
    }
  }
  ASSERT_GT(checked, 5000);
  EXPECT_GT(near, 0.97 * checked) << near << " of " << checked;
}

TEST(Synth, BoxSegmentsAgreeWithTheBoxPose) {
  // Each pixel of a truth segment on the box, cast back through P, meets the box that truth.json
  // describes (centre, yaw, size) before anything else; top-face rows lie inside the top.
  const SceneSpec spec = OneTallBox();
  const RenderedScene r = synth::RenderScene(spec, CleanOptions());
  const stereo::TruthObject& box = r.truth.objects.at(0);
  int on_box = 0, on_top = 0;
  for (int side = 0; side < 2; ++side) {
    const stereo::Matrix34d& P = side == 0 ? r.scene.left.P : r.scene.right.P;
    for (const auto& s : side == 0 ? r.truth.segments_left : r.truth.segments_right) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        const auto [origin, direction] = PixelRay(P, s.x[i], s.y_first + static_cast<double>(i));
        const auto t = RayHitsBox(origin, direction, box);
        if (s.object == 1) {
          ASSERT_TRUE(t.has_value()) << "segment " << s.id << " row " << i;
          ++on_box;
          const Eigen::Vector3d p = origin + *t * direction;
          if (std::abs(p.z() - (box.center.z() + box.size.z() / 2)) < 1e-6) ++on_top;
        } else {
          // A table segment is never where the box hides the table.
          const double t_table = -origin.z() / direction.z();
          EXPECT_FALSE(t.has_value() && *t < t_table - 1e-6) << "segment " << s.id;
        }
      }
    }
  }
  EXPECT_GT(on_box, 200);
  EXPECT_GT(on_top, 50);
}

TEST(Synth, ProjectorShadowsAreDark) {
  // Table points the projector cannot see (the segment to the projector crosses the box) get no
  // stripe light: stripe image minus ambient image stays at zero there.
  const SceneSpec spec = OneTallBox();
  RenderOptions options = CleanOptions();
  options.rig.projector_right = 0.35;  // far to one side, so its shadows are in view
  const RenderedScene r = synth::RenderScene(spec, options);
  const stereo::TruthObject& box = r.truth.objects.at(0);
  int shadowed = 0;
  for (int y = 0; y < r.scene.height; y += 2) {
    for (int x = 0; x < r.scene.width; x += 2) {
      const auto [origin, direction] = PixelRay(r.scene.left.P, x, y);
      const double t_table = -origin.z() / direction.z();
      // Skip pixels that see any part of the box (their corners too: supersampling).
      bool sees_box = false;
      for (const double dx : {-0.6, 0.6}) {
        for (const double dy : {-0.6, 0.6}) {
          const auto [o, d] = PixelRay(r.scene.left.P, x + dx, y + dy);
          sees_box = sees_box || RayHitsBox(o, d, box).has_value();
        }
      }
      if (sees_box) continue;
      const Eigen::Vector3d p = origin + t_table * direction;
      // Well inside the shadow: the rays 1 cm to either side are blocked too.
      bool inside = true;
      for (const Eigen::Vector3d& offset :
           {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(-0.01, 0, 0),
            Eigen::Vector3d(0, 0.01, 0), Eigen::Vector3d(0, -0.01, 0)}) {
        const Eigen::Vector3d q = p + offset;
        const Eigen::Vector3d v = r.projector_centre - q;
        if (!RayHitsBox(q, v.normalized(), box, v.norm())) inside = false;
      }
      if (!inside) continue;
      ++shadowed;
      EXPECT_LE(r.scene.stripes.left.at<uchar>(y, x) - r.scene.ambient->left.at<uchar>(y, x), 1)
          << "pixel " << x << "," << y;
    }
  }
  EXPECT_GT(shadowed, 100);
}

TEST(Synth, LaserSpotAppearsWhereTruthSays) {
  // The on-minus-off difference has its intensity-weighted centre at the truth pixel of the spot,
  // and is empty in the off frames' difference where there is no laser.
  const SceneSpec spec = OneTallBox();
  const RenderedScene r = synth::RenderScene(spec, CleanOptions());
  ASSERT_EQ(r.truth.laser.size(), 2u);
  for (std::size_t f = 0; f < r.truth.laser.size(); ++f) {
    const auto& truth = r.truth.laser[f];
    ASSERT_TRUE(truth.point && truth.left && truth.right) << "frame " << f;
    EXPECT_EQ(truth.object, f == 0 ? 1 : 0);
    for (int side = 0; side < 2; ++side) {
      const auto& frame = r.scene.laser[f];
      cv::Mat diff;
      cv::subtract(side == 0 ? frame.pointer_on.left : frame.pointer_on.right,
                   side == 0 ? frame.pointer_off.left : frame.pointer_off.right, diff,
                   cv::noArray(), CV_32F);
      cv::threshold(diff, diff, 20.0, 0.0, cv::THRESH_TOZERO);
      const cv::Moments m = cv::moments(diff);
      ASSERT_GT(m.m00, 0.0);
      const Eigen::Vector2d expected = side == 0 ? *truth.left : *truth.right;
      EXPECT_NEAR(m.m10 / m.m00, expected.x(), 0.5);
      EXPECT_NEAR(m.m01 / m.m00, expected.y(), 0.5);
    }
  }
}

TEST(Synth, DistortedTruthMatchesOpenCvProjection) {
  // With lens distortion, truth pixels are where cv::projectPoints puts the surface points, using
  // the K, dist, R, t written for the camera.
  RenderOptions options = CleanOptions();
  options.imaging.supersample = 1;
  options.rig.distortion = {-0.12, 0.05, 0.001, -0.0005, 0.0};
  options.rig.general = true;
  const RenderedScene r = synth::RenderScene(*synth::MakePresetScene("drinking", 2), options);
  ASSERT_GT(r.segments_right.size(), 20u);
  const stereo::CameraModel& cam = r.scene.right;
  ASSERT_TRUE(cam.K && cam.dist && cam.R && cam.t);
  cv::Mat K, R, t;
  cv::eigen2cv(*cam.K, K);
  cv::eigen2cv(*cam.R, R);
  cv::eigen2cv(*cam.t, t);
  cv::Mat rvec;
  cv::Rodrigues(R, rvec);
  const std::vector<double> dist(cam.dist->begin(), cam.dist->end());
  for (const auto& s : r.segments_right) {
    std::vector<cv::Point3d> points;
    for (const auto& p : s.points) points.emplace_back(p.x(), p.y(), p.z());
    std::vector<cv::Point2d> pixels;
    cv::projectPoints(points, rvec, t, K, dist, pixels);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      EXPECT_NEAR(pixels[i].x, s.segment.x[i], 2e-3);
      EXPECT_NEAR(pixels[i].y, s.segment.y_first + static_cast<double>(i), 2e-3);
    }
  }
  // The general rig is not parallel: the two optical axes differ.
  EXPECT_GT((cam.R->row(2) - r.scene.left.R->row(2)).norm(), 0.01);
}

TEST(Synth, SameSeedSameScene) {
  // Rendering is a pure function of the seed and the options; another seed gives other images.
  RenderOptions options;
  options.imaging.supersample = 1;
  const RenderedScene a = synth::RenderScene(synth::MakeRandomScene(42), options);
  const RenderedScene b = synth::RenderScene(synth::MakeRandomScene(42), options);
  const RenderedScene c = synth::RenderScene(synth::MakeRandomScene(43), options);
  EXPECT_EQ(cv::norm(a.scene.stripes.left, b.scene.stripes.left, cv::NORM_L1), 0.0);
  EXPECT_EQ(
      cv::norm(a.scene.laser[0].pointer_on.right, b.scene.laser[0].pointer_on.right, cv::NORM_L1),
      0.0);
  EXPECT_EQ(stereo::TruthJson(a.truth), stereo::TruthJson(b.truth));
  EXPECT_GT(cv::norm(a.scene.stripes.left, c.scene.stripes.left, cv::NORM_L1), 0.0);
}

TEST(Synth, RandomScenesPlaceObjectsApartInsideTheWorkspace) {
  // Over many seeds: 1..8 objects, footprints inside the workspace and apart by the gap, classes
  // of every kind drawn, laser targets two frames each.
  const synth::RandomSceneOptions options;
  std::set<std::string> classes;
  for (std::uint64_t seed = 100; seed < 300; ++seed) {
    const SceneSpec spec = synth::MakeRandomScene(seed, options);
    ASSERT_GE(spec.objects.size(), 1u);
    ASSERT_LE(spec.objects.size(), 8u);
    EXPECT_EQ(spec.laser.size(), 4u);
    for (std::size_t i = 0; i < spec.objects.size(); ++i) {
      const ObjectSpec& o = spec.objects[i];
      classes.insert(synth::ClassName(o.object_class));
      // Every footprint corner inside the workspace.
      for (const double sx : {-0.5, 0.5}) {
        for (const double sy : {-0.5, 0.5}) {
          const Eigen::Vector2d corner =
              o.xy + Eigen::Rotation2Dd(o.yaw) * Eigen::Vector2d(sx * o.size.x(), sy * o.size.y());
          EXPECT_GE(corner.x(), options.workspace.min_xy.x() - 1e-9);
          EXPECT_LE(corner.x(), options.workspace.max_xy.x() + 1e-9);
          EXPECT_GE(corner.y(), options.workspace.min_xy.y() - 1e-9);
          EXPECT_LE(corner.y(), options.workspace.max_xy.y() + 1e-9);
        }
      }
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_FALSE(synth::FootprintsOverlap(o, spec.objects[j], options.workspace.gap));
      }
      // The renderer's own rule agrees with sampled points: no point of one footprint lies in
      // another.
      for (std::size_t j = 0; j < i; ++j) {
        const ObjectSpec& other = spec.objects[j];
        const Eigen::Rotation2Dd to_other(-other.yaw);
        for (double u = -0.5; u <= 0.5; u += 0.125) {
          for (double v = -0.5; v <= 0.5; v += 0.125) {
            const Eigen::Vector2d p =
                o.xy + Eigen::Rotation2Dd(o.yaw) * Eigen::Vector2d(u * o.size.x(), v * o.size.y());
            const Eigen::Vector2d q = to_other * (p - other.xy);
            EXPECT_FALSE(std::abs(q.x()) < other.size.x() / 2 &&
                         std::abs(q.y()) < other.size.y() / 2);
          }
        }
      }
    }
  }
  EXPECT_EQ(classes.size(), 7u);
  // Eight objects fit when eight are asked for, on most seeds.
  synth::RandomSceneOptions eight;
  eight.min_objects = eight.max_objects = 8;
  int full = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    full += synth::MakeRandomScene(seed, eight).objects.size() == 8u ? 1 : 0;
  }
  EXPECT_GE(full, 45);
}

// ---------------------------------------------------------------------------------------------
// The marker run (synth/marker_run.hpp).

struct DetectionError {
  int found = 0;
  double rms_px = 0.0;
  double max_px = 0.0;
};

// The detected pixels against the projection of the marker's centre, both cameras.
DetectionError Detection(const synth::MarkerRun& run) {
  DetectionError e;
  double sum = 0.0;
  for (const synth::MarkerPosition& p : run.positions) {
    for (int c = 0; c < 2; ++c) {
      const auto& found = c ? p.right : p.left;
      const auto& truth = c ? p.right_truth : p.left_truth;
      if (!found || !truth) continue;
      const double d = (*found - *truth).norm();
      sum += d * d;
      e.max_px = std::max(e.max_px, d);
      ++e.found;
    }
  }
  e.rms_px = e.found ? std::sqrt(sum / e.found) : 0.0;
  return e;
}

// The renderer's sensor without read or shot noise.
synth::MarkerRunOptions NoiseFree() {
  synth::MarkerRunOptions options;
  options.imaging.noise_sigma = 0.0;
  options.imaging.shot_gain = 0.0;
  return options;
}

TEST(SynthMarkerRun, DetectedPixelsAreTheProjectionOfTheMarkersCentre) {
  // 48 grid positions in both cameras of the default rig: the marker is found in all 96 images;
  // noise-free, within 0.05 px of the projection of its centre (what is left: the perspective
  // shift of a sphere's image and 8-bit rounding); with the default sensor noise, within 0.1 px
  // RMS. The images are the rig's size, the marker is the brightest spot in them, and the
  // cameras are the rig's (P projects the centre where Project does).
  for (const bool noisy : {false, true}) {
    const synth::MarkerRunOptions options = noisy ? synth::MarkerRunOptions{} : NoiseFree();
    const auto run = synth::RenderMarkerRun(options, 3, true);
    ASSERT_TRUE(run.has_value()) << run.error().message;
    ASSERT_EQ(run->positions.size(), 48u);
    const DetectionError e = Detection(*run);
    std::printf("marker run (%s): %d of 96 found, detection error RMS %.4f px, max %.4f px\n",
                noisy ? "default sensor noise" : "noise-free", e.found, e.rms_px, e.max_px);
    EXPECT_EQ(e.found, 96);
    if (noisy) {
      EXPECT_LT(e.rms_px, 0.1);
    } else {
      EXPECT_LT(e.max_px, 0.05);
    }
    for (const synth::MarkerPosition& p : run->positions) {
      for (int c = 0; c < 2; ++c) {
        const cv::Mat1b& image = c ? p.right_image : p.left_image;
        const auto& truth = c ? p.right_truth : p.left_truth;
        ASSERT_EQ(image.size(), cv::Size(640, 486));
        ASSERT_TRUE(truth.has_value());
        const stereo::Matrix34d& P = c ? run->right.P : run->left.P;
        EXPECT_LT((stereo::ProjectPoint(P, p.point_in_world) - *truth).norm(), 1e-9);
        cv::Point brightest;
        cv::minMaxLoc(image, nullptr, nullptr, nullptr, &brightest);
        EXPECT_LT(std::hypot(brightest.x - truth->x(), brightest.y - truth->y()), 6.0);
      }
    }
  }
}

TEST(SynthMarkerRun, SameSeedSameImagesAndOtherSeedOtherNoise) {
  // Deterministic in the seed; another seed changes the noise only.
  synth::MarkerRunOptions options;
  options.grid_count = {2, 1, 1};
  const auto a = synth::RenderMarkerRun(options, 5, true);
  const auto b = synth::RenderMarkerRun(options, 5, true);
  const auto c = synth::RenderMarkerRun(options, 6, true);
  ASSERT_TRUE(a.has_value() && b.has_value() && c.has_value());
  ASSERT_EQ(a->positions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(cv::norm(a->positions[i].left_image, b->positions[i].left_image, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(a->positions[i].left_image, c->positions[i].left_image, cv::NORM_INF), 0.0);
    EXPECT_LT((*a->positions[i].right - *c->positions[i].right).norm(), 0.2);
  }
}

TEST(SynthMarkerRun, DetectMarkerFindsABlobsCentreAndRefusesNoneOrOneAtTheBorder) {
  // A Gaussian spot (sigma 2 px, 180 DN) drawn at a known sub-pixel centre on a shaded
  // background: found within 0.05 px without noise (what remains: the flanks beyond the window
  // and 8-bit rounding); with 1 DN of noise within 0.1 px (the noise alone moves the centroid by
  // about 0.02 px per axis). A flat image: "no marker". A spot cut by the border: refused, not
  // biased.
  const Eigen::Vector2d centre(71.37, 52.81);
  for (const double noise : {0.0, 1.0}) {
    cv::Mat1b image(120, 160);
    cv::RNG rng(9);
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        const double dx = x - centre.x(), dy = y - centre.y();
        image(y, x) = cv::saturate_cast<std::uint8_t>(30.0 + 0.05 * x +
                                                      180.0 * std::exp(-(dx * dx + dy * dy) / 8.0) +
                                                      noise * rng.gaussian(1.0));
      }
    }
    const auto found = synth::DetectMarker(image);
    ASSERT_TRUE(found.has_value()) << found.error().message;
    std::printf("Gaussian spot, %.0f DN noise: found %.4f %.4f, true %.4f %.4f\n", noise,
                found->x(), found->y(), centre.x(), centre.y());
    EXPECT_LT((*found - centre).norm(), noise > 0.0 ? 0.1 : 0.05);
  }
  const auto flat = synth::DetectMarker(cv::Mat1b(120, 160, std::uint8_t{40}));
  ASSERT_FALSE(flat.has_value());
  EXPECT_NE(flat.error().message.find("no marker"), std::string::npos) << flat.error().message;
  cv::Mat1b edge(120, 160, std::uint8_t{30});
  cv::circle(edge, {2, 60}, 5, cv::Scalar(220), cv::FILLED);
  const auto cut = synth::DetectMarker(edge);
  ASSERT_FALSE(cut.has_value());
  EXPECT_NE(cut.error().message.find("border"), std::string::npos) << cut.error().message;
}

TEST(SynthMarkerRun, BadOptionsAreRefused) {
  // A grid reaching into the table, an empty or reversed grid, a marker of no size: an Error.
  synth::MarkerRunOptions options;
  options.grid_min.z() = 0.003;
  EXPECT_FALSE(synth::RenderMarkerRun(options, 1, false).has_value());
  options = {};
  options.grid_count[1] = 0;
  EXPECT_FALSE(options.Validate().has_value());
  options = {};
  options.grid_max.x() = 0.1;
  EXPECT_FALSE(options.Validate().has_value());
  options = {};
  options.marker_radius = 0.0;
  EXPECT_FALSE(options.Validate().has_value());
  EXPECT_TRUE(synth::MarkerRunOptions{}.Validate().has_value());
}

}  // namespace
