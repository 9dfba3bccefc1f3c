// stripe-eval's report: the blob scores in the result JSON (and back, for `merge`), and the
// summary printed at the end of a run.
#pragma once

#include <nlohmann/json.hpp>

#include "stereo/perception_score.hpp"

namespace stripe_eval {

// The "blobs" object of a result: counts, medians of the errors and, by truth class, objects
// whole, missed, split and merged.
nlohmann::json BlobsJson(const stereo::BlobScore& b);

// A scene's objects not found whole and its spurious blobs (per_scene's "failures"): for each,
// its `kind` (missed, split, merged, spurious) and `xy_m` (the object's centre or the blob's
// centroid, world XY); for an object, its index in truth.json's objects (`object`), `class`,
// `blobs` (how many lie on it), `truth_pairs` and `truth_rows`; for a spurious blob, its id
// (`blob`).
nlohmann::json FailuresJson(const stereo::BlobScore& b);

// The counts of BlobsJson's object (the errors are not in it: `merge` reads them from "sums").
stereo::BlobScore BlobsFromJson(const nlohmann::json& b);

// Scenes, broken scenes, and each result (all of them, or the best F1 per matcher when there
// are more than 12): pairs, points, blobs with their classes, times, and the scenes whose blobs
// were not all whole (from "per_scene", when the run wrote it).
void PrintSummary(const nlohmann::json& out);

}  // namespace stripe_eval
