// Pictures the tools draw for a person: the two images of a pair side by side, one colour per
// matched pair, the blobs' boxes, what an evaluation got wrong, and an atomic PNG write.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/match.hpp"
#include "stereo/perception.hpp"
#include "stereo/perception_score.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"

namespace tools {

// Left and right (grey or BGR) side by side as one BGR image, scaled by `gain`.
cv::Mat SideBySide(const cv::Mat& left, const cv::Mat& right, double gain = 1.0);

// A bright colour for pair `index`; golden-angle hues keep neighbouring pairs apart.
cv::Scalar PairColour(int index);

// The perception frame for a person: segments in grey, pairs in one colour on both sides, each
// blob's box (its footprint rectangle from the table up to its height) in white with its id; on
// a rig that needed rectification, over the rectified images the segments come from.
cv::Mat PerceptionOverlay(const stereo::Scene& scene, const stereo::SceneStripes& stripes,
                          const std::vector<stereo::SegmentPair>& pairs,
                          const std::vector<stereo::Blob>& blobs);

// Over a PerceptionOverlay: each object not whole as its truth box in red, labelled with its class
// and how it failed (missed, split, merged), and each spurious blob's box in orange.
void DrawFailures(cv::Mat& canvas, const stereo::Scene& scene, const stereo::SceneStripes& stripes,
                  const stereo::SceneTruth& truth, const std::vector<stereo::Blob>& blobs,
                  const std::vector<stereo::BlobFailure>& failures);

// Encodes `image` as PNG and writes FILE atomically; the message names the file.
stereo::Expected<void> WritePng(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace tools
