// Writes the models the MuJoCo 3.x test loads (a generated performer's true skeleton, whole, legs
// only and whole with markers, each as avatar.xml + scene.xml) and reference.json: what
// MuJoCo 2.2.2 makes of each (counts, total mass, site positions at the keyframe), for
// load_mjcf.mjs to compare with.
//
//   write_reference_models DIR
//
// Exits 1, with the message, when MuJoCo 2.2.2 itself refuses a model or warns.

#include <humsynth/mjcf_export/avatar_mjcf.h>
#include <humsynth/mjcf_export/scene_mjcf.h>
#include <humsynth/sim/mujoco_model.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/synthetic/performer.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

namespace {

using humsynth::synth::Skeleton;

Skeleton Legs(Skeleton s) {
  const std::set<std::string> keep = {"pelvis",  "thigh_l", "shank_l", "foot_l",
                                      "thigh_r", "shank_r", "foot_r"};
  s.segments.erase(std::remove_if(s.segments.begin(), s.segments.end(),
                                  [&](const auto& seg) { return !keep.count(seg.name); }),
                   s.segments.end());
  s.joints.erase(std::remove_if(s.joints.begin(), s.joints.end(),
                                [&](const auto& j) { return !keep.count(j.child); }),
                 s.joints.end());
  return s;
}

// A marker on every segment, one with a label its site name had to change: the marker sites
// (their own group) must load in MuJoCo 3 too, at the same positions.
Skeleton WithMarkers(Skeleton s) {
  std::vector<std::string> sites;
  double k = 0.0;
  for (const humsynth::synth::SegmentDef& segment : s.segments) {
    humsynth::synth::SkeletonMarker m;
    m.label = segment.name + (k == 0.0 ? ":ASI" : "_m");
    m.segment = segment.name;
    m.local = Eigen::Vector3d(0.05 - 0.01 * k, 0.03, -0.02 + 0.005 * k);
    m.site = humsynth::synth::MarkerSiteName(m.label, sites);
    sites.push_back(m.site);
    s.markers.push_back(m);
    k += 1.0;
  }
  return s;
}

nlohmann::ordered_json Describe(const std::string& file) {
  namespace sim = humsynth::sim;
  sim::ModelPtr m = sim::LoadModelFromFile(file);
  const std::vector<std::string> warnings = sim::TakeMujocoWarnings();
  if (!warnings.empty()) throw std::runtime_error(file + ": MuJoCo 2.2.2 warned: " + warnings[0]);
  sim::DataPtr d = sim::MakeData(*m);
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  nlohmann::ordered_json sites = nlohmann::ordered_json::object();
  for (int s = 0; s < m->nsite; ++s) {
    sites[mj_id2name(m.get(), mjOBJ_SITE, s)] = {d->site_xpos[3 * s], d->site_xpos[3 * s + 1],
                                                 d->site_xpos[3 * s + 2]};
  }
  return {{"file", std::filesystem::absolute(file).string()},
          {"nbody", m->nbody},
          {"njnt", m->njnt},
          {"nq", m->nq},
          {"nv", m->nv},
          {"nu", m->nu},
          {"nsite", m->nsite},
          {"nsensor", m->nsensor},
          {"nkey", m->nkey},
          {"ngeom", m->ngeom},
          {"ncam", m->ncam},
          {"total_mass", mj_getTotalmass(m.get())},
          {"sites_at_keyframe", sites}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_reference_models DIR\n";
    return 2;
  }
  try {
    humsynth::synth::PerformerOptions options;
    options.frames = 2;
    const Skeleton truth = humsynth::synth::GeneratePerformer(options).truth;
    nlohmann::ordered_json reference;
    reference["mujoco_version"] = humsynth::sim::MujocoVersionString();
    reference["models"] = nlohmann::ordered_json::array();
    for (const auto& [name, skeleton] : {std::pair{"whole", truth}, std::pair{"legs", Legs(truth)},
                                         std::pair{"markers", WithMarkers(truth)}}) {
      const std::filesystem::path dir = std::filesystem::path(argv[1]) / name;
      std::filesystem::create_directories(dir);
      humsynth::mjcf_export::WriteAvatar((dir / "avatar.xml").string(), skeleton);
      humsynth::mjcf_export::WriteScene(dir.string());
      reference["models"].push_back(Describe((dir / "avatar.xml").string()));
      reference["models"].push_back(Describe((dir / "scene.xml").string()));
    }
    humsynth::synth::WriteFileAtomically(
        (std::filesystem::path(argv[1]) / "reference.json").string(), reference.dump(2) + "\n");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "write_reference_models: " << e.what() << "\n";
    return 1;
  }
}
