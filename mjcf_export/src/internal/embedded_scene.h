#pragma once

namespace humsynth::mjcf_export::internal {

/// The text of scenes/avatar_scene.xml as it was at build time.
const char* EmbeddedAvatarScene();

}  // namespace humsynth::mjcf_export::internal
