// The learned classes written back as a plan-world/1 file (read again by ParseWorldYaml).
#include <cstdio>

#include "plan/knowledge.hpp"
#include "stereo/file_io.hpp"

namespace plan {
namespace fs = std::filesystem;

namespace {

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

std::string PointYaml(const ObjectPoint& p) {
  return "extent: " + Vec(p.extent) + ", offset: " + Vec(p.offset);
}

}  // namespace

std::string LearnedYaml(const WorldBase& world) {
  std::string out =
      "# Classes taught by the user or learned by the planner (written by libplan; a\n"
      "# plan-world/1 file like world.yaml, read after it).\nformat: plan-world/1\nclasses:\n";
  for (const auto& [name, c] : world.Classes()) {
    if (!c.learned) continue;
    out += "  " + name + ":\n";
    out += "    tier: " + std::string(TierName(c.tier)) + "\n";
    if (!c.parent.empty()) out += "    parent: " + c.parent + "\n";
    if (c.shape) out += "    shape: " + *c.shape.value + "\n";
    if (c.dimensions) out += "    dimensions: " + Vec(*c.dimensions.value) + "\n";
    if (c.weight) out += "    weight: " + Num(*c.weight.value) + "\n";
    if (c.approach) out += "    approach: { " + PointYaml(*c.approach.value) + " }\n";
    if (c.grasp_points) {
      out += "    grasp_points:\n";
      for (const GraspPoint& g : *c.grasp_points.value) {
        out += "      - { name: " + g.name + ", " + PointYaml(g.at);
        if (g.width) out += ", width: " + Num(*g.width);
        if (g.measured) out += ", width: measured";
        out += " }\n";
      }
    }
    if (c.constraints) {
      out += "    constraints: [";
      for (std::size_t i = 0; i < c.constraints.value->size(); ++i) {
        out += (i ? ", " : "") + (*c.constraints.value)[i];
      }
      out += "]\n";
    }
    if (!c.plan_fragments.empty()) {
      out += "    plan_fragments:\n";
      for (const auto& [slot, steps] : c.plan_fragments) {
        out += "      " + slot + ":\n";
        for (const FragmentStep& s : *steps.value) {
          out += "        - { primitive: " + s.primitive;
          if (s.at) out += ", " + PointYaml(*s.at);
          if (s.width) out += ", width: " + Num(*s.width);
          out += " }\n";
        }
      }
    }
  }
  return out;
}

Expected<void> SaveLearned(const WorldBase& world, const fs::path& file) {
  if (file.has_parent_path() && !fs::is_directory(file.parent_path())) {
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec)
      return stereo::Unexpected(file.string() + ": cannot create its folder: " + ec.message());
  }
  return stereo::WriteFileAtomically(file, LearnedYaml(world));
}

}  // namespace plan
