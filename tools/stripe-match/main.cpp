// stripe-match: the perception pipeline on one scene: stripe extraction in both images, the
// segment matcher, triangulation of the matched pairs.
//
//   stripe-match datasets/samples/put-that-there --json /tmp/ptt.json --overlay /tmp/ptt.png
//   stripe-match SCENE --matcher assignment --weights 0.2,0.5,0.3 --ply /tmp/points.ply
//
// With a truth.json beside the scene it also prints the pair precision and recall.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/perception_flags.hpp"
#include "common/picture.hpp"
#include "common/point_cloud.hpp"
#include "common/tool.hpp"
#include "stereo/file_io.hpp"
#include "stereo/match.hpp"
#include "stereo/perception.hpp"
#include "stereo/perception_score.hpp"
#include "stereo/scene.hpp"
#include "stereo/segmentation.hpp"
#include "stereo/stripes.hpp"
#include "stereo/triangulate.hpp"
#include "stereo/truth.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kTool = "stripe-match";

nlohmann::json SegmentsJson(const std::vector<stereo::StripeSegment>& segments) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : segments) {
    std::vector<double> x;
    for (const float v : s.x) x.push_back(std::round(v * 1000.0) / 1000.0);
    out.push_back({{"id", s.id}, {"y_first", s.y_first}, {"x", x}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Extracts stripe segments in both images, matches them and triangulates the pairs.\n"
      "  e.g. stripe-match datasets/samples/put-that-there --json /tmp/ptt.json "
      "--overlay /tmp/ptt.png",
      kTool};
  fs::path scene_folder, json_out, ply_out, pcd_out, overlay_out;
  std::string matcher_name = "ordered";
  tools::PerceptionFlags flags;
  app.add_option("scene", scene_folder, "scene folder (stripe-scene/1)")->required();
  app.add_option("--matcher", matcher_name, "paper | assignment | ordered")->capture_default_str();
  tools::AddPerceptionFlags(app, flags);
  app.add_option("--json", json_out, "write segments, pairs, blobs and timing here");
  app.add_option("--ply", ply_out, "write the triangulated points here (binary PLY, PCL)")
      ->check([](const std::string& v) {
        return fs::path(v).extension() == ".ply" ? "" : "--ply wants a file ending in .ply";
      });
  app.add_option("--pcd", pcd_out, "write the triangulated points here (binary PCD, PCL)")
      ->check([](const std::string& v) {
        return fs::path(v).extension() == ".pcd" ? "" : "--pcd wants a file ending in .pcd";
      });
  app.add_option("--overlay", overlay_out, "write a picture of the segments and pairs here");
  if (const int code = tools::Parse(app, argc, argv); code >= 0) return code;

  const auto matcher = stereo::ParseMatcher(matcher_name);
  if (!matcher) return tools::BadInput(kTool, "--matcher: " + matcher.error().message);
  if (const int code = tools::CheckOutputFolders(kTool, {json_out, ply_out, pcd_out, overlay_out});
      code >= 0) {
    return code;
  }
  auto parsed = tools::PerceptionOptionsFrom(flags);
  if (!parsed) return tools::BadInput(kTool, parsed.error().message);
  stereo::PerceptionOptions perception_options = *parsed;
  perception_options.matcher = *matcher;

  const auto scene = stereo::ReadScene(scene_folder);
  if (!scene) return tools::BadInput(kTool, scene.error().message);
  const auto stripes = stereo::ExtractScene(*scene, perception_options);
  if (!stripes)
    return tools::BadInput(kTool, scene_folder.string() + ": " + stripes.error().message);
  const auto frame = stereo::RecoverScene(*scene, *stripes, perception_options);
  if (!frame) return tools::BadInput(kTool, scene_folder.string() + ": " + frame.error().message);
  const auto* left = &stripes->left;
  const auto* right = &stripes->right;
  const auto* matched = &frame->matched;
  const auto& polylines = frame->polylines;
  const auto* segmentation = &frame->segmentation;
  const auto& options = frame->match;
  const std::size_t points = frame->points();
  const double extract_ms = frame->timing.extraction_ms, match_ms = frame->timing.matching_ms,
               triangulate_ms = frame->timing.triangulation_ms,
               segment_ms = frame->timing.segmentation_ms;

  std::printf("%s: %zu left and %zu right segments, %zu pairs (%s matcher), %zu 3D points\n",
              scene_folder.string().c_str(), left->segments.size(), right->segments.size(),
              matched->pairs.size(), stereo::MatcherName(*matcher), points);
  std::printf(
      "time: extraction %.2f ms, matching %.3f ms, triangulation %.2f ms, "
      "segmentation %.2f ms\n",
      extract_ms, match_ms, triangulate_ms, segment_ms);
  for (const auto& b : segmentation->blobs) {
    std::printf(
        "blob %d: %d points, centre (%.3f, %.3f, %.3f), yaw %+.2f, size %.3f x %.3f x %.3f m\n",
        b.id, b.points, b.centroid.x(), b.centroid.y(), b.centroid.z(), b.yaw, b.size.x(),
        b.size.y(), b.size.z());
  }
  if (!left->empty_reason.empty()) std::printf("left: %s\n", left->empty_reason.c_str());
  if (!matched->empty_reason.empty()) std::printf("pairs: %s\n", matched->empty_reason.c_str());

  nlohmann::json out = {
      {"segments",
       {{"left", SegmentsJson(left->segments)}, {"right", SegmentsJson(right->segments)}}},
      {"pairs", nlohmann::json::array()},
      {"matcher", stereo::MatcherName(*matcher)},
      {"weights", options.alpha},
      {"points", points},
      {"timing_ms",
       {{"extraction", extract_ms}, {"matching", match_ms}, {"triangulation", triangulate_ms}}}};
  out["blobs"] = nlohmann::json::array();
  out["timing_ms"]["segmentation"] = segment_ms;
  for (const auto& b : segmentation->blobs) {
    out["blobs"].push_back({{"id", b.id},
                            {"centroid", {b.centroid.x(), b.centroid.y(), b.centroid.z()}},
                            {"yaw", b.yaw},
                            {"size", {b.size.x(), b.size.y(), b.size.z()}},
                            {"points", b.points}});
  }
  for (const auto& p : matched->pairs) {
    out["pairs"].push_back({{"left", left->segments[p.left].id},
                            {"right", right->segments[p.right].id},
                            {"penalty", p.penalty}});
  }
  if (fs::exists(scene_folder / "truth.json")) {
    const auto truth = stereo::ReadTruth(scene_folder / "truth.json");
    if (!truth) return tools::BadInput(kTool, truth.error().message);
    const stereo::FrameScore frame_score = stereo::ScoreFrame(*scene, *stripes, *frame, *truth);
    const auto& score = frame_score.pairs;
    std::printf(
        "truth: pair precision %.3f, recall %.3f, F1 %.3f (%d of %d predicted correct); points "
        "%.3f / %.3f; 3D RMS %.2f mm\n",
        score.precision(), score.recall(), score.f1(), score.correct, score.predicted,
        frame_score.points.precision(), frame_score.points.recall(), 1000 * frame_score.rms_3d_m());
    out["score"] = {
        {"precision", score.precision()},
        {"recall", score.recall()},
        {"f1", score.f1()},
        {"points",
         {{"precision", frame_score.points.precision()}, {"recall", frame_score.points.recall()}}},
        {"rms_3d_m", frame_score.rms_3d_m()}};
  }
  if (!json_out.empty()) {
    if (auto w = stereo::WriteFileAtomically(json_out, out.dump(1) + "\n"); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  for (const fs::path& cloud_out : {ply_out, pcd_out}) {
    if (cloud_out.empty()) continue;
    if (auto w = tools::WritePointCloud(cloud_out, polylines, segmentation->labels); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  if (!overlay_out.empty()) {
    const cv::Mat picture =
        tools::PerceptionOverlay(*scene, *stripes, matched->pairs, segmentation->blobs);
    if (auto w = tools::WritePng(overlay_out, picture); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  return tools::kExitOk;
}
