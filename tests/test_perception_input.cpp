// The perception frame on bad input: empty, uniform, saturated or tiny images, images of the
// wrong size, a swapped or coincident camera pair, NaN in P. Each gives a clear error or an
// empty result with its reason, never a crash (the `asan` preset runs this under ASan + UBSan).
#include <gtest/gtest.h>

#include <limits>
#include <opencv2/imgproc.hpp>

#include "stereo/perception.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"
#include "temp_folder.hpp"

namespace {

using stereo::testing::Contains;

const stereo::Scene& Rendered() {
  static const stereo::Scene scene = [] {
    synth::RandomSceneOptions random;
    random.min_objects = random.max_objects = 3;
    random.laser_targets = 0;
    synth::RenderOptions options;
    options.imaging.supersample = 1;
    return synth::RenderScene(synth::MakeRandomScene(741, random), options).scene;
  }();
  return scene;
}

TEST(PerceptionInput, ImagesWithoutStripesGiveAnEmptyFrameWithReasons) {
  for (const int value : {0, 128, 255}) {
    stereo::Scene s = Rendered();
    s.stripes.left.setTo(value);
    s.stripes.right.setTo(value);
    s.ambient.reset();
    const auto frame = stereo::Perceive(s);
    ASSERT_TRUE(frame.has_value()) << frame.error().message;
    EXPECT_TRUE(frame->matched.pairs.empty());
    EXPECT_FALSE(frame->matched.empty_reason.empty());
    EXPECT_TRUE(frame->segmentation.blobs.empty());
  }
}

TEST(PerceptionInput, EmptyTinyAndWrongSizeImagesAreErrorsOrEmpty) {
  stereo::Scene s = Rendered();
  s.stripes.left = cv::Mat();
  auto frame = stereo::Perceive(s);
  ASSERT_FALSE(frame.has_value());
  EXPECT_TRUE(Contains(frame.error().message, "left")) << frame.error().message;

  s = Rendered();
  cv::resize(s.stripes.right, s.stripes.right, cv::Size(320, 243));
  frame = stereo::Perceive(s);
  ASSERT_FALSE(frame.has_value());
  EXPECT_TRUE(Contains(frame.error().message, "right stripe image is 320x243"))
      << frame.error().message;

  // A tiny scene (4 x 3 pixels): no stripes, no crash.
  s = Rendered();
  s.width = 4;
  s.height = 3;
  s.ambient.reset();
  s.stripes.left = cv::Mat(3, 4, CV_8UC1, cv::Scalar(200));
  s.stripes.right = cv::Mat(3, 4, CV_8UC1, cv::Scalar(200));
  frame = stereo::Perceive(s);
  ASSERT_TRUE(frame.has_value()) << frame.error().message;
  EXPECT_TRUE(frame->matched.pairs.empty());
}

TEST(PerceptionInput, BadCameraPairsAreErrorsNamingThem) {
  stereo::Scene s = Rendered();
  std::swap(s.left, s.right);  // swapped: the "right" camera on the left
  auto frame = stereo::Perceive(s);
  ASSERT_FALSE(frame.has_value());
  EXPECT_TRUE(Contains(frame.error().message, "swapped")) << frame.error().message;

  s = Rendered();
  s.right = s.left;  // coincident: no baseline
  frame = stereo::Perceive(s);
  ASSERT_FALSE(frame.has_value());
  EXPECT_TRUE(Contains(frame.error().message, "baseline")) << frame.error().message;

  s = Rendered();
  s.left.P(1, 2) = std::numeric_limits<double>::quiet_NaN();
  frame = stereo::Perceive(s);
  ASSERT_FALSE(frame.has_value());
  EXPECT_TRUE(Contains(frame.error().message, "cameras.left")) << frame.error().message;
}

}  // namespace
