#include <humsynth/mjcf_export/chain_mjcf.h>
#include <humsynth/synth/base/number_format.h>
#include <tinyxml2.h>

#include <cmath>
#include <stdexcept>

namespace humsynth::mjcf_export {
namespace {

std::string FormatVector(const Eigen::Vector3d& v) {
  return FormatNumber(v.x()) + " " + FormatNumber(v.y()) + " " + FormatNumber(v.z());
}

}  // namespace

std::string FormatNumber(double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("refusing to write a non-finite number into MJCF");
  }
  return synth::FormatDouble(value);
}

std::vector<std::string> ChainLinkNames(const synth::Chain& chain,
                                        const ChainMjcfOptions& options) {
  if (options.link_names.empty()) {
    std::vector<std::string> names;
    for (const synth::Joint& joint : chain.joints) names.push_back(joint.name + "_link");
    return names;
  }
  if (options.link_names.size() != chain.joints.size()) {
    throw std::invalid_argument("chain '" + chain.name + "': expected " +
                                std::to_string(chain.joints.size()) + " link names, got " +
                                std::to_string(options.link_names.size()));
  }
  return options.link_names;
}

std::string ChainToMjcf(const synth::Chain& chain, const ChainMjcfOptions& options) {
  if (chain.joints.empty()) throw std::invalid_argument("chain '" + chain.name + "' has no joints");
  const std::vector<std::string> links = ChainLinkNames(chain, options);
  tinyxml2::XMLDocument doc;
  tinyxml2::XMLElement* root = doc.NewElement("mujoco");
  root->SetAttribute("model", options.model_name.c_str());
  doc.InsertFirstChild(root);

  // Radians and autolimits: the defaults differ between MuJoCo 2.2.2 and 3.x (MUJOCO_NOTES.md).
  tinyxml2::XMLElement* compiler = root->InsertNewChildElement("compiler");
  compiler->SetAttribute("angle", "radian");
  compiler->SetAttribute("autolimits", "true");

  tinyxml2::XMLElement* parent = root->InsertNewChildElement("worldbody");
  Eigen::Vector3d parent_origin = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < chain.joints.size(); ++k) {
    const synth::Joint& joint = chain.joints[k];
    const std::string& link = links[k];
    tinyxml2::XMLElement* body = parent->InsertNewChildElement("body");
    body->SetAttribute("name", link.c_str());
    body->SetAttribute("pos", FormatVector(joint.center - parent_origin).c_str());

    const std::vector<std::string> hinges = joint.HingeNames();
    for (std::size_t h = 0; h < hinges.size(); ++h) {
      tinyxml2::XMLElement* hinge = body->InsertNewChildElement("joint");
      hinge->SetAttribute("name", hinges[h].c_str());
      hinge->SetAttribute("type", "hinge");
      hinge->SetAttribute("pos", "0 0 0");
      hinge->SetAttribute("axis", FormatVector(joint.axes[h]).c_str());
    }
    // The link runs from this joint's centre to the next one's (or a short stub at the end).
    const Eigen::Vector3d link_end =
        k + 1 < chain.joints.size() ? Eigen::Vector3d(chain.joints[k + 1].center - joint.center)
                                    : Eigen::Vector3d(0.0, 0.0, -0.08);
    tinyxml2::XMLElement* geom = body->InsertNewChildElement("geom");
    geom->SetAttribute("name", (link + "_geom").c_str());
    geom->SetAttribute("type", "capsule");
    geom->SetAttribute("fromto", ("0 0 0 " + FormatVector(link_end)).c_str());
    geom->SetAttribute("size", FormatNumber(options.link_radius).c_str());

    tinyxml2::XMLElement* site = body->InsertNewChildElement("site");
    site->SetAttribute("name", (link + "_frame").c_str());
    site->SetAttribute("pos", "0 0 0");
    if (k + 1 == chain.joints.size()) {
      tinyxml2::XMLElement* end = body->InsertNewChildElement("site");
      end->SetAttribute("name", "chain_end");
      end->SetAttribute("pos", FormatVector(link_end).c_str());
    }
    parent = body;
    parent_origin = joint.center;
  }

  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

}  // namespace humsynth::mjcf_export
