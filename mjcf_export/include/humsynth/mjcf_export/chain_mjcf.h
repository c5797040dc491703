#pragma once

/// MJCF for a single serial chain: the smallest model that carries synthesized joints into
/// MuJoCo, used by the self-check and by tests that compare MuJoCo's kinematics with the
/// dual-quaternion chain of Eq. (6). The full avatar exporter builds on the same conventions.

#include <humsynth/synth/model/joint_models.h>

#include <string>
#include <vector>

namespace humsynth::mjcf_export {

/// Options for ChainToMjcf.
struct ChainMjcfOptions {
  std::string model_name = "humsynth_chain";
  /// One body name per joint: the link that joint moves. Empty means `<joint name>_link`.
  std::vector<std::string> link_names;
  /// Radius of the capsule drawn along each link, in metres.
  double link_radius = 0.03;
};

/// An MJCF document for `chain` fixed to the world. Every joint becomes a body at its centre
/// (frames world-aligned at the reference configuration, as docs/file-formats.md fixes, so qpos = 0
/// is the reference pose), its hinges become `hinge` joints named by Joint::HingeNames() along the
/// synthesized axes, and every body has a site `<link>_frame` at its origin plus `chain_end` at the
/// last body. Numbers are written with 17 significant digits so they round-trip a double.
/// Throws std::invalid_argument for an empty chain or a wrong number of link names.
std::string ChainToMjcf(const synth::Chain& chain, const ChainMjcfOptions& options = {});

/// The body names ChainToMjcf gives the links: options.link_names, or `<joint name>_link`.
std::vector<std::string> ChainLinkNames(const synth::Chain& chain,
                                        const ChainMjcfOptions& options = {});

/// `value` with enough digits to round-trip (%.17g); throws std::invalid_argument for NaN or
/// infinity, which MuJoCo would load silently or with only a warning.
std::string FormatNumber(double value);

}  // namespace humsynth::mjcf_export
