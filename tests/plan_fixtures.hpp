// Shared by the libplan suites: the bundled knowledge base, a small table of blobs, and a
// planner over them.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "plan/blobs.hpp"
#include "plan/knowledge.hpp"
#include "plan/planner.hpp"

namespace plan::testing {

inline std::filesystem::path BundledKb() {
  return std::filesystem::path(HMI_SOURCE_DIR) / "libplan/kb";
}

// blob 0: a book lying flat; 1: a mug-like blob (round body and a handle along x); 2: a
// cup-sized cylinder turned by 0.5 rad; 3: an appliance-sized box; 4: a straw.
inline std::vector<Blob> TableBlobs() {
  auto blob = [](int id, Eigen::Vector3d c, double yaw, Eigen::Vector3d size) {
    return Blob{id, c, yaw, size, 300};
  };
  return {blob(0, {0.50, 0.05, 0.015}, 0.3, {0.18, 0.12, 0.03}),
          blob(1, {0.40, -0.15, 0.05}, 0.0, {0.11, 0.08, 0.10}),
          blob(2, {0.55, -0.20, 0.05}, 0.5, {0.08, 0.08, 0.10}),
          blob(3, {0.45, 0.20, 0.08}, 0.0, {0.22, 0.14, 0.16}),
          blob(4, {0.30, 0.10, 0.10}, 0.0, {0.006, 0.006, 0.20})};
}

inline std::string TableBlobsJson() {
  return R"({"blobs": [
 {"id": 0, "centroid": [0.50, 0.05, 0.015], "yaw": 0.3, "size": [0.18, 0.12, 0.03], "points": 300},
 {"id": 1, "centroid": [0.40, -0.15, 0.05], "yaw": 0.0, "size": [0.11, 0.08, 0.10], "points": 300},
 {"id": 2, "centroid": [0.55, -0.20, 0.05], "yaw": 0.5, "size": [0.08, 0.08, 0.10], "points": 300},
 {"id": 3, "centroid": [0.45, 0.20, 0.08], "yaw": 0.0, "size": [0.22, 0.14, 0.16], "points": 300},
 {"id": 4, "centroid": [0.30, 0.10, 0.10], "yaw": 0.0, "size": [0.006, 0.006, 0.20], "points": 300}
]})";
}

inline KnowledgeBase LoadBundled(const std::filesystem::path& learned = {}) {
  auto kb = LoadKnowledgeBase(BundledKb(), learned);
  if (!kb) ADD_FAILURE() << kb.error().message;
  return kb.has_value() ? std::move(*kb) : KnowledgeBase{};
}

inline Planner MakePlanner(const std::filesystem::path& learned = {}) {
  KnowledgeBase kb = LoadBundled(learned);
  DomainBase domain = DomainBase::FromBlobs(TableBlobs(), kb.world);
  return Planner(std::move(kb), std::move(domain), learned);
}

// The steps of REPLY whose template chain contains NAME.
inline std::vector<Step> Via(const Reply& reply, const std::string& name) {
  std::vector<Step> steps;
  for (const Step& s : reply.steps) {
    for (const std::string& v : s.via) {
      if (v == name) {
        steps.push_back(s);
        break;
      }
    }
  }
  return steps;
}

inline bool HasConstraint(const Step& s, const std::string& c) {
  for (const std::string& x : s.constraints) {
    if (x == c) return true;
  }
  return false;
}

}  // namespace plan::testing
