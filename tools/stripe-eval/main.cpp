// stripe-eval: the perception pipeline over a dataset of rendered scenes, scored against each
// scene's truth.json, for one or many matcher configurations.
//
//   stripe-eval --dataset /tmp/eval-set --json /tmp/eval.json
//   stripe-eval --dataset /tmp/eval-set --matcher paper --sweep 0.05 --csv /tmp/sweep.csv
//   stripe-eval --dataset /tmp/eval-set --shard 0/4 --json part0.json   (one of four nodes)
//   stripe-eval merge part0.json part1.json part2.json part3.json --json /tmp/eval.json
//   stripe-eval --dataset /tmp/eval-set --matcher ordered --failures-dir /tmp/failures
//
// Extraction runs once per scene; each configuration (matcher x weights) then matches,
// triangulates and segments. Scenes are spread over --jobs threads. A scene that cannot be read
// is listed under "broken" with its reason and the rest are evaluated. Outputs are written
// atomically.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/perception_flags.hpp"
#include "common/picture.hpp"
#include "common/progress.hpp"
#include "common/tool.hpp"
#include "stereo/file_io.hpp"
#include "stereo/perception.hpp"
#include "stereo/perception_score.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "stripe-eval/report.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using stripe_eval::BlobsFromJson;
using stripe_eval::BlobsJson;
using stripe_eval::FailuresJson;
using stripe_eval::PrintSummary;
using tools::PerceptionFlags;

namespace {

constexpr const char* kTool = "stripe-eval";

struct Config {
  stereo::Matcher matcher = stereo::Matcher::kOrdered;
  std::array<double, 3> alpha{0.3, 0.3, 0.4};
};

// Sums over scenes: everything additive, so that shards merge exactly.
struct Totals {
  stereo::PairScore pairs;
  stereo::PointScore points;
  stereo::PairScore pairs_followed;
  double squared_error_3d_m2 = 0.0;
  long points_3d = 0;
  double squared_error_1m_m2 = 0.0;
  long points_1m = 0;
  stereo::BlobScore blobs;
  std::vector<double> total_ms;  // per scene: matching + triangulation + segmentation
  std::vector<double> matching_ms, triangulation_ms, segmentation_ms;  // per scene
};

struct SceneOutcome {
  std::string name;
  std::string broken;  // reason, or empty
  double extraction_ms = 0.0;
  std::vector<stereo::FrameScore> scores;        // one per config
  std::vector<double> recover_ms;                // one per config
  std::vector<stereo::PerceptionTiming> timing;  // one per config
  int segments = 0;                              // left and right together
  std::string picture_error;                     // --failures-dir: why its picture is missing
};

std::vector<fs::path> ListScenes(const fs::path& dataset) {
  std::vector<fs::path> scenes;
  if (fs::exists(dataset / "scene.yaml")) return {dataset};
  for (const auto& entry : fs::directory_iterator(dataset)) {
    if (entry.is_directory() && entry.path().filename().string().front() != '.' &&
        fs::exists(entry.path() / "scene.yaml")) {
      scenes.push_back(entry.path());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

// With `failures_dir`, a scene whose blobs are not all whole (one configuration) gets a picture
// there, FOLDER-NAME.png: PerceptionOverlay with DrawFailures over it.
SceneOutcome EvaluateScene(const fs::path& folder, const std::vector<Config>& configs,
                           const stereo::PerceptionOptions& base, bool score_blobs,
                           const fs::path& failures_dir) {
  SceneOutcome out;
  out.name = folder.filename().string();
  const auto scene = stereo::ReadScene(folder);
  if (!scene) {
    out.broken = scene.error().message;
    return out;
  }
  const auto truth = stereo::ReadTruth(folder / "truth.json");
  if (!truth) {
    out.broken = truth.error().message;
    return out;
  }
  const auto stripes = stereo::ExtractScene(*scene, base);
  if (!stripes) {
    out.broken = folder.string() + ": " + stripes.error().message;
    return out;
  }
  out.extraction_ms = stripes->extraction_ms;
  out.segments = static_cast<int>(stripes->left.segments.size() + stripes->right.segments.size());
  const stereo::FrameScorer scorer(*scene, *stripes, *truth);
  for (const Config& c : configs) {
    stereo::PerceptionOptions options = base;
    options.matcher = c.matcher;
    options.match.alpha = c.alpha;
    options.segment = score_blobs;
    const auto frame = stereo::RecoverScene(*scene, *stripes, options);
    if (!frame) {
      out.broken = folder.string() + ": " + frame.error().message;
      out.scores.clear();
      return out;
    }
    out.scores.push_back(scorer.Score(*frame));
    const stereo::BlobScore& blobs = out.scores.back().blobs;
    if (!failures_dir.empty() && score_blobs && !blobs.failures.empty()) {
      cv::Mat picture = tools::PerceptionOverlay(*scene, *stripes, frame->matched.pairs,
                                                 frame->segmentation.blobs);
      tools::DrawFailures(picture, *scene, *stripes, *truth, frame->segmentation.blobs,
                          blobs.failures);
      if (auto w = tools::WritePng(failures_dir / (out.name + ".png"), picture); !w) {
        out.picture_error = w.error().message;
      }
    }
    out.recover_ms.push_back(frame->timing.matching_ms + frame->timing.triangulation_ms +
                             frame->timing.segmentation_ms);
    out.timing.push_back(frame->timing);
  }
  return out;
}

double Round(double v, double unit) { return std::round(v / unit) * unit; }

// One result line of the JSON; "sums" carries what `merge` needs to add shards exactly.
json ResultJson(const Config& c, const Totals& t, bool with_blobs) {
  const double rms = t.points_3d > 0 ? std::sqrt(t.squared_error_3d_m2 / double(t.points_3d)) : 0.0;
  json r = {
      {"matcher", stereo::MatcherName(c.matcher)},
      {"weights", {Round(c.alpha[0], 1e-9), Round(c.alpha[1], 1e-9), Round(c.alpha[2], 1e-9)}},
      {"precision", t.pairs.precision()},
      {"recall", t.pairs.recall()},
      {"f1", t.pairs.f1()},
      {"points",
       json::object({{"precision", t.points.precision()}, {"recall", t.points.recall()}})},
      {"followed", json::object({{"precision", t.pairs_followed.precision()},
                                 {"recall", t.pairs_followed.recall()},
                                 {"f1", t.pairs_followed.f1()}})},
      {"rms_3d_m", rms},
      {"rms_3d_1m_m",
       t.points_1m > 0 ? std::sqrt(t.squared_error_1m_m2 / double(t.points_1m)) : 0.0},
      {"time_ms_median", stereo::Median(t.total_ms)},
      {"timing_ms_median", json::object({{"matching", stereo::Median(t.matching_ms)},
                                         {"triangulation", stereo::Median(t.triangulation_ms)},
                                         {"segmentation", stereo::Median(t.segmentation_ms)}})},
      {"sums",
       {{"predicted", t.pairs.predicted},
        {"correct", t.pairs.correct},
        {"truth_pairs", t.pairs.truth_pairs},
        {"found", t.pairs.found},
        {"points",
         json::array({t.points.predicted, t.points.correct, t.points.findable, t.points.found})},
        {"followed", json::array({t.pairs_followed.predicted, t.pairs_followed.correct,
                                  t.pairs_followed.truth_pairs, t.pairs_followed.found})},
        {"squared_error_3d_m2", t.squared_error_3d_m2},
        {"points_3d", t.points_3d},
        {"squared_error_1m_m2", t.squared_error_1m_m2},
        {"points_1m", t.points_1m},
        {"time_ms", t.total_ms},
        {"matching_ms", t.matching_ms},
        {"triangulation_ms", t.triangulation_ms},
        {"segmentation_ms", t.segmentation_ms}}}};
  if (with_blobs) {
    r["blobs"] = BlobsJson(t.blobs);
    r["sums"]["blob_errors"] = {{"centroid_m", t.blobs.centroid_error_m},
                                {"height_m", t.blobs.height_error_m},
                                {"yaw_deg", t.blobs.yaw_error_deg}};
  }
  return r;
}

std::string Csv(const json& results) {
  std::ostringstream csv;
  csv << "matcher,alpha_x,alpha_y,alpha_length,precision,recall,f1,rms_3d_m,time_ms_median\n";
  for (const auto& r : results) {
    csv << r["matcher"].get<std::string>() << ',' << r["weights"][0] << ',' << r["weights"][1]
        << ',' << r["weights"][2] << ',' << r["precision"] << ',' << r["recall"] << ',' << r["f1"]
        << ',' << r["rms_3d_m"] << ',' << r["time_ms_median"] << '\n';
  }
  return csv.str();
}

int WriteOutputs(const json& out, const fs::path& json_out, const fs::path& csv_out) {
  if (!json_out.empty()) {
    if (auto w = stereo::WriteFileAtomically(json_out, out.dump(1) + "\n"); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  if (!csv_out.empty()) {
    if (auto w = stereo::WriteFileAtomically(csv_out, Csv(out["results"])); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  return tools::kExitOk;
}

std::vector<std::array<double, 3>> Simplex(double step) {
  const int k = static_cast<int>(std::lround(1.0 / step));
  std::vector<std::array<double, 3>> out;
  for (int a = 0; a <= k; ++a) {
    for (int b = 0; a + b <= k; ++b) {
      out.push_back({double(a) / k, double(b) / k, double(k - a - b) / k});
    }
  }
  return out;
}

// A result line read back: its configuration and the sums ResultJson wrote (json exceptions on
// missing keys).
std::pair<Config, Totals> FromJson(const json& r) {
  Config c;
  const auto matcher = stereo::ParseMatcher(r.at("matcher").get<std::string>());
  if (!matcher) throw std::invalid_argument(matcher.error().message);
  c.matcher = *matcher;
  c.alpha = r.at("weights").get<std::array<double, 3>>();
  const json& s = r.at("sums");
  Totals t;
  t.pairs = {s.at("predicted").get<int>(), s.at("correct").get<int>(),
             s.at("truth_pairs").get<int>(), s.at("found").get<int>()};
  const json& p = s.at("points");
  t.points = {p.at(0).get<long>(), p.at(1).get<long>(), p.at(2).get<long>(), p.at(3).get<long>()};
  const json& f = s.at("followed");
  t.pairs_followed = {f.at(0).get<int>(), f.at(1).get<int>(), f.at(2).get<int>(),
                      f.at(3).get<int>()};
  t.squared_error_3d_m2 = s.at("squared_error_3d_m2").get<double>();
  t.points_3d = s.at("points_3d").get<long>();
  t.squared_error_1m_m2 = s.at("squared_error_1m_m2").get<double>();
  t.points_1m = s.at("points_1m").get<long>();
  t.total_ms = s.at("time_ms").get<std::vector<double>>();
  t.matching_ms = s.at("matching_ms").get<std::vector<double>>();
  t.triangulation_ms = s.at("triangulation_ms").get<std::vector<double>>();
  t.segmentation_ms = s.at("segmentation_ms").get<std::vector<double>>();
  if (s.contains("blob_errors")) {
    t.blobs = BlobsFromJson(r.at("blobs"));
    const json& e = s.at("blob_errors");
    t.blobs.centroid_error_m = e.at("centroid_m").get<std::vector<double>>();
    t.blobs.height_error_m = e.at("height_m").get<std::vector<double>>();
    t.blobs.yaw_error_deg = e.at("yaw_deg").get<std::vector<double>>();
  }
  return {c, t};
}

Totals& operator+=(Totals& into, const Totals& from) {
  into.pairs += from.pairs;
  into.points += from.points;
  into.pairs_followed += from.pairs_followed;
  into.squared_error_3d_m2 += from.squared_error_3d_m2;
  into.points_3d += from.points_3d;
  into.squared_error_1m_m2 += from.squared_error_1m_m2;
  into.points_1m += from.points_1m;
  into.blobs += from.blobs;
  for (auto [to, add] : {std::pair{&into.total_ms, &from.total_ms},
                         {&into.matching_ms, &from.matching_ms},
                         {&into.triangulation_ms, &from.triangulation_ms},
                         {&into.segmentation_ms, &from.segmentation_ms}}) {
    to->insert(to->end(), add->begin(), add->end());
  }
  return into;
}

int Merge(const std::vector<fs::path>& parts, const fs::path& json_out, const fs::path& csv_out) {
  json merged;
  struct Merged {
    Config config;
    Totals totals;
    bool blobs = false;
  };
  std::map<std::string, Merged> results;  // key: matcher + weights
  std::vector<std::string> order;
  int scenes = 0;
  json broken = json::array();
  json per_scene = json::array();
  for (const auto& part : parts) {
    const auto text = stereo::ReadTextFile(part);
    if (!text) return tools::BadInput(kTool, text.error().message);
    try {
      const json j = json::parse(*text);
      scenes += j.at("scenes").get<int>();
      for (const auto& b : j.at("broken")) broken.push_back(b);
      if (j.contains("per_scene")) {
        for (const auto& p : j["per_scene"]) per_scene.push_back(p);
      }
      for (const auto& r : j.at("results")) {
        const std::string key = r.at("matcher").get<std::string>() + r.at("weights").dump();
        const auto [config, totals] = FromJson(r);
        const bool blobs = r.at("sums").contains("blob_errors");
        if (!results.count(key)) {
          results[key] = {config, totals, blobs};
          order.push_back(key);
          continue;
        }
        if (results[key].blobs != blobs) {
          return tools::BadInput(kTool, part.string() + ": blobs scored in some parts only");
        }
        results[key].totals += totals;
      }
    } catch (const std::exception& e) {
      return tools::BadInput(kTool, part.string() + ": not a stripe-eval result: " + e.what());
    }
  }
  json out_results = json::array();
  for (const auto& key : order) {
    const Merged& m = results[key];
    out_results.push_back(ResultJson(m.config, m.totals, m.blobs));
  }
  merged = {{"scenes", scenes}, {"results", out_results}, {"broken", broken}};
  if (!per_scene.empty()) {
    std::sort(per_scene.begin(), per_scene.end(), [](const json& a, const json& b) {
      return a["scene"].get<std::string>() < b["scene"].get<std::string>();
    });
    merged["per_scene"] = per_scene;
  }
  PrintSummary(merged);
  return WriteOutputs(merged, json_out, csv_out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs the perception pipeline over a dataset and scores it against truth.json.\n"
      "  e.g. stripe-eval --dataset /tmp/eval-set --json /tmp/eval.json",
      kTool};
  app.require_subcommand(0, 1);
  fs::path dataset, json_out, csv_out, failures_dir;
  std::vector<std::string> matcher_names;
  double sweep = 0.0;
  std::string shard;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool blobs_flag = false, no_blobs = false, quiet = false;
  bool per_scene_flag = false, no_per_scene = false;
  PerceptionFlags flags;
  tools::AddPerceptionFlags(app, flags);
  app.add_option("--dataset", dataset, "a dataset folder (scene folders inside) or one scene");
  app.add_option("--matcher", matcher_names, "paper | assignment | ordered (repeat; default all)");
  app.add_option("--sweep", sweep, "every weight triple on the simplex at this step (e.g. 0.05)");
  app.add_option("--shard", shard, "i/N: only scenes i, i+N, i+2N, ... (0 <= i < N)");
  app.add_option("--jobs", jobs, "threads (default: all cores)")->check(CLI::Range(1, 256));
  app.add_flag("--blobs", blobs_flag, "score blobs even in a sweep");
  app.add_flag("--no-blobs", no_blobs, "do not segment or score blobs");
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_flag("--per-scene", per_scene_flag,
               "write each scene's scores (the default up to 12 configurations)");
  app.add_flag("--no-per-scene", no_per_scene, "write the aggregate only");
  app.add_option("--json", json_out, "write the results here");
  app.add_option("--csv", csv_out, "write one line per configuration here");
  app.add_option("--failures-dir", failures_dir,
                 "a picture of each scene not whole here (one configuration): SCENE.png, the "
                 "objects not whole in red, spurious blobs in orange");
  auto* merge = app.add_subcommand("merge", "adds up the JSON of shards into one result");
  std::vector<fs::path> parts;
  fs::path merge_json, merge_csv;
  merge->add_option("parts", parts, "shard results (stripe-eval --shard ... --json)")->required();
  merge->add_option("--json", merge_json, "write the merged results here")->required();
  merge->add_option("--csv", merge_csv, "write one line per configuration here");
  if (const int code = tools::Parse(app, argc, argv); code >= 0) return code;
  if (*merge) return Merge(parts, merge_json, merge_csv);

  if (dataset.empty()) return tools::BadInput(kTool, "--dataset is required (see --help)");
  if (!fs::is_directory(dataset)) {
    return tools::BadInput(kTool, "--dataset " + dataset.string() + ": not a folder");
  }
  int shard_index = 0, shard_count = 1;
  if (!shard.empty()) {
    char slash = 0;
    std::istringstream in(shard);
    if (!(in >> shard_index >> slash >> shard_count) || slash != '/' || !in.eof() ||
        shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
      return tools::BadInput(kTool, "--shard must be i/N with 0 <= i < N (got '" + shard + "')");
    }
  }
  std::vector<stereo::Matcher> matchers;
  if (matcher_names.empty()) matcher_names = {"paper", "assignment", "ordered"};
  for (const auto& name : matcher_names) {
    const auto m = stereo::ParseMatcher(name);
    if (!m) return tools::BadInput(kTool, "--matcher: " + m.error().message);
    matchers.push_back(*m);
  }
  std::vector<std::array<double, 3>> alphas;
  if (sweep != 0.0) {
    if (!flags.weights.empty()) {
      return tools::BadInput(kTool, "--weights and --sweep exclude each other");
    }
    const double k = 1.0 / sweep;
    if (!(sweep > 0.0 && sweep <= 0.5) || std::abs(k - std::round(k)) > 1e-6) {
      return tools::BadInput(
          kTool, "--sweep must divide 1 (0.05, 0.1, 0.25, ...), got " + std::to_string(sweep));
    }
    alphas = Simplex(sweep);
  } else if (!flags.weights.empty()) {
    alphas = {{flags.weights[0], flags.weights[1], flags.weights[2]}};
  }
  const auto parsed = tools::PerceptionOptionsFrom(flags);
  if (!parsed) return tools::BadInput(kTool, parsed.error().message);
  const stereo::PerceptionOptions base = *parsed;
  if (alphas.empty()) alphas = {base.match.alpha};
  std::vector<Config> configs;
  for (const auto m : matchers) {
    for (const auto& a : alphas) configs.push_back({m, a});
  }
  for (const Config& c : configs) {
    stereo::MatchOptions check = base.match;
    check.alpha = c.alpha;
    if (auto v = check.Validate(); !v)
      return tools::BadInput(kTool, "--weights: " + v.error().message);
  }
  if (auto v = base.Validate(); !v) return tools::BadInput(kTool, v.error().message);
  const bool score_blobs = !no_blobs && (blobs_flag || sweep == 0.0);
  if (!failures_dir.empty()) {
    if (configs.size() != 1 || !score_blobs) {
      return tools::BadInput(kTool,
                             "--failures-dir needs one configuration with blobs (one "
                             "--matcher, no --sweep, no --no-blobs)");
    }
    std::error_code error;
    fs::create_directories(failures_dir, error);
    if (error || !fs::is_directory(failures_dir)) {
      return tools::BadInput(kTool, "--failures-dir " + failures_dir.string() +
                                        ": cannot make the folder" +
                                        (error ? " (" + error.message() + ")" : ""));
    }
  }

  std::vector<fs::path> scenes;
  try {
    for (std::size_t i = 0; const auto& s : ListScenes(dataset)) {
      if (static_cast<int>(i++ % shard_count) == shard_index) scenes.push_back(s);
    }
  } catch (const fs::filesystem_error& e) {
    return tools::BadInput(kTool, "--dataset " + dataset.string() + ": " + e.what());
  }
  if (scenes.empty()) {
    return tools::BadInput(kTool, "--dataset " + dataset.string() +
                                      ": no scene folders (with scene.yaml) in this shard");
  }

  std::vector<SceneOutcome> outcomes(scenes.size());
  std::atomic<std::size_t> next{0};
  tools::Progress progress("scenes", static_cast<int>(scenes.size()), !quiet);
  auto worker = [&] {
    for (std::size_t i; (i = next++) < scenes.size();) {
      outcomes[i] = EvaluateScene(scenes[i], configs, base, score_blobs, failures_dir);
      progress.Advance();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, int(scenes.size())); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  progress.Finish();

  std::vector<Totals> totals(configs.size());
  json broken = json::array();
  int evaluated = 0;
  std::vector<double> extraction_ms;
  for (const auto& o : outcomes) {
    if (!o.broken.empty()) {
      broken.push_back({{"scene", o.name}, {"reason", o.broken}});
      continue;
    }
    ++evaluated;
    extraction_ms.push_back(o.extraction_ms);
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const auto& s = o.scores[c];
      totals[c].pairs += s.pairs;
      totals[c].points += s.points;
      totals[c].pairs_followed += s.pairs_followed;
      totals[c].squared_error_3d_m2 += s.squared_error_3d_m2;
      totals[c].points_3d += s.points_3d;
      totals[c].squared_error_1m_m2 += s.squared_error_1m_m2;
      totals[c].points_1m += s.points_1m;
      totals[c].blobs += s.blobs;
      totals[c].total_ms.push_back(o.recover_ms[c]);
      totals[c].matching_ms.push_back(o.timing[c].matching_ms);
      totals[c].triangulation_ms.push_back(o.timing[c].triangulation_ms);
      totals[c].segmentation_ms.push_back(o.timing[c].segmentation_ms);
    }
  }
  json results = json::array();
  for (std::size_t c = 0; c < configs.size(); ++c) {
    results.push_back(ResultJson(configs[c], totals[c], score_blobs));
  }
  json out = {{"scenes", evaluated},
              {"dataset", dataset.string()},
              {"shard", shard.empty() ? "0/1" : shard},
              {"extraction_ms_median", stereo::Median(extraction_ms)},
              {"results", results},
              {"broken", broken}};
  if (per_scene_flag || (!no_per_scene && configs.size() <= 12)) {
    json scenes_out = json::array();
    for (const auto& o : outcomes) {
      if (!o.broken.empty()) continue;
      json rows = json::array();
      for (std::size_t c = 0; c < configs.size(); ++c) {
        const auto& sc = o.scores[c];
        const auto& tm = o.timing[c];
        json r = {
            {"matcher", stereo::MatcherName(configs[c].matcher)},
            {"weights", configs[c].alpha},
            {"precision", sc.pairs.precision()},
            {"recall", sc.pairs.recall()},
            {"f1", sc.pairs.f1()},
            {"points", {{"precision", sc.points.precision()}, {"recall", sc.points.recall()}}},
            {"rms_3d_m", sc.rms_3d_m()},
            {"timing_ms",
             {{"matching", tm.matching_ms},
              {"triangulation", tm.triangulation_ms},
              {"segmentation", tm.segmentation_ms}}}};
        if (score_blobs) {
          r["blobs"] = {{"objects", sc.blobs.objects},
                        {"whole", sc.blobs.whole},
                        {"missed", sc.blobs.missed},
                        {"split", sc.blobs.split},
                        {"merged", sc.blobs.merged},
                        {"spurious", sc.blobs.spurious},
                        {"scenes_whole", sc.blobs.scenes_whole},
                        {"centroid_error_m_median", stereo::Median(sc.blobs.centroid_error_m)},
                        {"yaw_error_deg_median", stereo::Median(sc.blobs.yaw_error_deg)},
                        {"failures", FailuresJson(sc.blobs)}};
        }
        rows.push_back(r);
      }
      scenes_out.push_back({{"scene", o.name},
                            {"segments", o.segments},
                            {"extraction_ms", o.extraction_ms},
                            {"results", rows}});
    }
    out["per_scene"] = scenes_out;
  }
  PrintSummary(out);
  if (const int code = WriteOutputs(out, json_out, csv_out); code != tools::kExitOk) return code;
  for (const auto& o : outcomes) {
    if (!o.picture_error.empty())
      return tools::BadInput(kTool, "--failures-dir: " + o.picture_error);
  }
  return evaluated > 0 ? tools::kExitOk : tools::kExitBadInput;
}
