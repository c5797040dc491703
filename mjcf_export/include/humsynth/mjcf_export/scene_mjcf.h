#pragma once

/// The scene a run folder opens in MuJoCo's viewer (`mujoco-simulate DIR/scene.xml`): the floor,
/// lights and sky of `scenes/avatar_scene.xml` (compiled into the library, so no data folder is
/// needed) around an `<include>`d avatar.

#include <string>

namespace humsynth::mjcf_export {

/// scenes/avatar_scene.xml with its `<include file=…>` naming `avatar_file`, a path relative to
/// the scene file (MuJoCo resolves includes from the including file's folder). Throws
/// std::invalid_argument for an empty name.
std::string SceneMjcf(const std::string& avatar_file = "avatar.xml");

/// Writes `dir`/scene.xml (SceneMjcf) whole or not at all; `dir` must exist. Returns its path.
std::string WriteScene(const std::string& dir, const std::string& avatar_file = "avatar.xml");

}  // namespace humsynth::mjcf_export
