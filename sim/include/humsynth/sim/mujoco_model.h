#pragma once

/// Owning MuJoCo model and data, loading with clear errors, and MuJoCo's global error and warning
/// handlers turned into C++ exceptions and a per-thread warning log.

#include <humsynth/synth/math/dual_quaternion.h>
#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace humsynth::sim {

/// A MuJoCo error (mju_error) raised during a call; MuJoCo's default would prompt on stdin, write
/// MUJOCO_LOG.TXT in the working directory and exit.
class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& message) : std::runtime_error(message) {}
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Installs humsynth's handlers for mju_user_error (throws MujocoError) and mju_user_warning
/// (appends to this thread's warning log). Idempotent; every loader below calls it.
void InstallMujocoHandlers();

/// Returns and clears the warnings MuJoCo raised on this thread since the last call.
std::vector<std::string> TakeMujocoWarnings();

/// Compiles MJCF text. `name` is used in messages and as the virtual file name, so relative
/// includes are not resolved. Throws InputError carrying MuJoCo's message (with its line number).
/// Compiler warnings are added to the thread's warning log.
ModelPtr LoadModelFromString(const std::string& xml, const std::string& name = "model.xml");

/// MJCF texts by file name, for LoadModelFromMemory. MuJoCo's virtual file system knows a file by
/// its base name in lower case, so a folder before the name only names the file in messages:
/// `<include file="avatar.xml"/>` finds the entry "/some/run/avatar.xml".
using MjcfFiles = std::map<std::string, std::string>;

/// Compiles `main`, one of `files`, with its includes taken from `files` through MuJoCo's virtual
/// file system: a model and the files it includes compiled without a file on disk. Messages name
/// `main`. Throws InputError as LoadModelFromString does, and when two of `files` share a base
/// name; std::invalid_argument when `main` is not one of `files`.
ModelPtr LoadModelFromMemory(const MjcfFiles& files, const std::string& main);

/// Compiles an MJCF file from disk (includes resolved relative to it); errors as above.
ModelPtr LoadModelFromFile(const std::string& path);

/// mj_makeData for `model`, never null (throws MujocoError).
DataPtr MakeData(const mjModel& model);

/// Id of the named object of `type`; throws std::out_of_range naming it when absent.
int RequireId(const mjModel& model, mjtObj type, const std::string& name);

/// The world pose of site `site_id` after mj_kinematics (or mj_forward), as a unit dual
/// quaternion. MuJoCo stores site_xmat row-major, so it is transposed into Eigen here.
synth::DualQuaterniond SitePose(const mjModel& model, const mjData& data, int site_id);

/// MuJoCo's library version as "2.2.2".
std::string MujocoVersionString();

}  // namespace humsynth::sim
