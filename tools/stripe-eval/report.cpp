// See report.hpp.
#include "stripe-eval/report.hpp"

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace stripe_eval {

using nlohmann::json;

namespace {

json ByClassJson(const stereo::BlobScore& b) {
  json classes = json::object();
  for (const auto& [name, c] : b.by_class) {
    classes[name] = {{"objects", c.objects},
                     {"whole", c.whole},
                     {"missed", c.missed},
                     {"split", c.split},
                     {"merged", c.merged}};
  }
  return classes;
}

}  // namespace

json BlobsJson(const stereo::BlobScore& b) {
  return {{"objects", b.objects},
          {"whole", b.whole},
          {"missed", b.missed},
          {"split", b.split},
          {"merged", b.merged},
          {"spurious", b.spurious},
          {"scenes", b.scenes},
          {"scenes_whole", b.scenes_whole},
          {"centroid_error_m_median", stereo::Median(b.centroid_error_m)},
          {"height_error_m_median", stereo::Median(b.height_error_m)},
          {"yaw_error_deg_median", stereo::Median(b.yaw_error_deg)},
          {"by_class", ByClassJson(b)}};
}

json FailuresJson(const stereo::BlobScore& b) {
  json failures = json::array();
  for (const stereo::BlobFailure& f : b.failures) {
    json one = {{"kind", f.kind}, {"xy_m", {f.xy.x(), f.xy.y()}}};
    if (f.object >= 0) {
      one["object"] = f.object, one["class"] = f.class_name, one["blobs"] = f.blobs;
      one["truth_pairs"] = f.truth_pairs, one["truth_rows"] = f.truth_rows;
    } else {
      one["blob"] = f.blob;
    }
    failures.push_back(std::move(one));
  }
  return failures;
}

stereo::BlobScore BlobsFromJson(const json& b) {
  stereo::BlobScore t;
  t.objects = b.at("objects").get<int>();
  t.whole = b.at("whole").get<int>();
  t.missed = b.at("missed").get<int>();
  t.split = b.at("split").get<int>();
  t.merged = b.at("merged").get<int>();
  t.spurious = b.at("spurious").get<int>();
  t.scenes = b.at("scenes").get<int>();
  t.scenes_whole = b.at("scenes_whole").get<int>();
  if (b.contains("by_class")) {  // results written before 2026-12-13 have none
    for (const auto& [name, c] : b.at("by_class").items()) {
      t.by_class[name] = {c.at("objects").get<int>(), c.at("whole").get<int>(),
                          c.at("missed").get<int>(), c.at("split").get<int>(),
                          c.at("merged").get<int>()};
    }
  }
  return t;
}

namespace {

// The scenes of per_scene whose result c has blobs not all whole, up to 20 named.
void PrintScenesNotWhole(const json& out, std::size_t c) {
  if (!out.contains("per_scene")) return;
  std::vector<std::string> names;
  for (const auto& scene : out["per_scene"]) {
    const auto& results = scene["results"];
    if (c >= results.size() || !results[c].contains("blobs")) return;
    const auto& b = results[c]["blobs"];
    if (b.contains("scenes_whole") && b["scenes_whole"].get<int>() == 0) {
      names.push_back(scene["scene"].get<std::string>());
    }
  }
  if (names.empty()) return;
  std::printf("           scenes not whole (%zu):", names.size());
  for (std::size_t k = 0; k < names.size() && k < 20; ++k) std::printf(" %s", names[k].c_str());
  if (names.size() > 20) std::printf(" and %zu more", names.size() - 20);
  std::printf("\n");
}

// The objects not whole, by class and how: "straw 3 missed, 1 split; box 2 merged".
void PrintNotWholeByClass(const json& by_class) {
  std::string text;
  for (const auto& [name, c] : by_class.items()) {
    std::string kinds;
    for (const char* kind : {"missed", "split", "merged"}) {
      const int count = c.value(kind, 0);
      if (count == 0) continue;
      kinds += (kinds.empty() ? "" : ", ") + std::to_string(count) + " " + kind;
    }
    if (!kinds.empty()) text += (text.empty() ? "" : "; ") + name + " " + kinds;
  }
  if (!text.empty()) std::printf("\n           not whole: %s", text.c_str());
}

}  // namespace

void PrintSummary(const json& out) {
  std::printf("%d scenes evaluated, %zu broken", out["scenes"].get<int>(), out["broken"].size());
  if (out.contains("extraction_ms_median")) {
    std::printf("; extraction %.2f ms a scene (median)", out["extraction_ms_median"].get<double>());
  }
  std::printf("\n");
  for (const auto& b : out["broken"]) {
    std::printf("  broken: %s: %s\n", b["scene"].get<std::string>().c_str(),
                b["reason"].get<std::string>().c_str());
  }
  // Everything when short; otherwise the best F1 per matcher.
  std::map<std::string, const json*> best;
  for (const auto& r : out["results"]) {
    const auto& m = r["matcher"].get_ref<const std::string&>();
    if (!best.count(m) || r["f1"].get<double>() > (*best[m])["f1"].get<double>()) best[m] = &r;
  }
  const bool all = out["results"].size() <= 12;
  auto line = [](const json& r) {
    std::printf(
        "%-10s weights %.2f,%.2f,%.2f  precision %.4f recall %.4f F1 %.4f  3D RMS %.2f mm"
        " (%.2f mm at 0.9-1.1 m)"
        "\n           points %.4f / %.4f; pairs by followed segment %.4f / %.4f",
        r["matcher"].get<std::string>().c_str(), r["weights"][0].get<double>(),
        r["weights"][1].get<double>(), r["weights"][2].get<double>(), r["precision"].get<double>(),
        r["recall"].get<double>(), r["f1"].get<double>(), 1000 * r["rms_3d_m"].get<double>(),
        1000 * r["rms_3d_1m_m"].get<double>(), r["points"]["precision"].get<double>(),
        r["points"]["recall"].get<double>(), r["followed"]["precision"].get<double>(),
        r["followed"]["recall"].get<double>());
    if (r.contains("blobs")) {
      const auto& b = r["blobs"];
      std::printf(
          "\n           blobs: %d/%d objects whole (%d missed, %d split, %d merged), %d spurious,"
          " %d/%d scenes whole; median errors centroid %.1f mm, height %.1f mm, box yaw %.1f deg",
          b["whole"].get<int>(), b["objects"].get<int>(), b["missed"].get<int>(),
          b["split"].get<int>(), b["merged"].get<int>(), b["spurious"].get<int>(),
          b["scenes_whole"].get<int>(), b["scenes"].get<int>(),
          1000 * b["centroid_error_m_median"].get<double>(),
          1000 * b["height_error_m_median"].get<double>(), b["yaw_error_deg_median"].get<double>());
      if (b.contains("by_class")) {
        std::printf("\n           by class (whole / objects):");
        for (const auto& [name, c] : b["by_class"].items()) {
          std::printf(" %s %d/%d", name.c_str(), c["whole"].get<int>(), c["objects"].get<int>());
        }
        PrintNotWholeByClass(b["by_class"]);
      }
    }
    if (r.contains("timing_ms_median")) {
      const auto& t = r["timing_ms_median"];
      std::printf(
          "\n           time per scene (medians): matching %.3f ms, triangulation %.3f ms, "
          "segmentation %.3f ms",
          t["matching"].get<double>(), t["triangulation"].get<double>(),
          t["segmentation"].get<double>());
    }
    std::printf("\n");
  };
  if (all) {
    for (std::size_t c = 0; c < out["results"].size(); ++c) {
      line(out["results"][c]);
      PrintScenesNotWhole(out, c);
    }
  } else {
    std::printf("best F1 of %zu configurations per matcher:\n", out["results"].size());
    for (const auto& [m, r] : best) line(*r);
  }
}

}  // namespace stripe_eval
