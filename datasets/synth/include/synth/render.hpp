// stripe-synth's renderer: a ray caster that turns a SceneSpec into a stripe-scene/1 scene
// (stripe and ambient image pairs, laser-pointer off/on pairs) and its truth.json.
//
// Physically plausible, not photo-real: Lambertian shading with per-object albedo under an
// ambient term and a lamp, optional Blinn-Phong highlights, the projector's stripe planes with
// a Gaussian angular profile, 1/r^2 fall-off and real projector shadows (a point the projector
// cannot see stays dark) and camera occlusion (a point hidden from a camera is absent there),
// supersampled pixels, defocus blur, Gaussian read noise plus shot noise, 8-bit quantisation
// and saturation. Laser frames: the pointer ray from the head to each target, the spot a small
// Gaussian where the ray first hits, and a small ambient gain change between off and on frames.
// Image values are in digital numbers (DN, 0..255).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "synth/rig.hpp"
#include "synth/scene_spec.hpp"
#include "synth/stripe_truth.hpp"

namespace synth {

struct ImagingOptions {
  int supersample = 2;    // S x S rays per pixel
  double ambient = 35.0;  // DN from diffuse room light at albedo 1
  double lamp = 45.0;     // DN from the lamp at albedo 1, normal incidence
  Eigen::Vector3d lamp_position = Eigen::Vector3d(0.7, 0.5, 1.8);
  double projector = 190.0;    // DN at a stripe's peak: albedo 1, normal incidence, 1 m
  double laser = 900.0;        // DN at the laser spot's peak at albedo 1 (saturates)
  double laser_sigma = 0.002;  // spot radius (standard deviation), metres
  bool specular = true;        // Blinn-Phong highlights on glossy objects
  double defocus_sigma = 0.6;  // Gaussian blur, pixels (0: sharp)
  double noise_sigma = 2.0;    // read noise, DN
  double shot_gain = 0.05;     // shot-noise variance per DN of signal
  double gain_jitter = 0.03;   // laser frames: ambient gain change up to +-3 %
  double background = 3.0;     // DN where a ray meets nothing
  bool laser_color = false;    // laser frames as BGR with a red spot (else grey)
};

struct RenderOptions {
  RigOptions rig;
  ProjectorOptions projector;
  ImagingOptions imaging;
  SegmentLinking linking;
};

struct RenderedScene {
  stereo::Scene scene;
  stereo::SceneTruth truth;
  // The geometry behind the truth, for tests and evaluation: the projector's planes and the
  // surface point of every row of every truth segment.
  std::vector<StripePlane> stripe_planes;
  Eigen::Vector3d projector_centre = Eigen::Vector3d::Zero();
  std::vector<SegmentWithPoints> segments_left;
  std::vector<SegmentWithPoints> segments_right;
};

// Renders every image of `spec` and its truth. Deterministic in spec.seed and the options.
RenderedScene RenderScene(const SceneSpec& spec, const RenderOptions& options);

// The sensor: signal (DN) + N(0, noise_sigma^2 + shot_gain x signal), rounded and saturated to
// 8 bits, the noise drawn from `rng`. Every grey image the renderer writes goes through it.
cv::Mat1b Expose(const cv::Mat1f& signal, const ImagingOptions& imaging, cv::RNG& rng);

}  // namespace synth
