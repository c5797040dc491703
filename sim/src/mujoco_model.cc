#include <humsynth/sim/mujoco_model.h>
#include <humsynth/synth/base/input_error.h>

#include <cstring>
#include <mutex>

namespace humsynth::sim {
namespace {

thread_local std::vector<std::string> warning_log;

void ThrowOnError(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void RecordWarning(const char* message) { warning_log.emplace_back(message); }

constexpr int kErrorSize = 1024;

// MuJoCo's messages span lines; one line reads better after "file: ".
std::string OneLine(const char* message) {
  std::string text(message);
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

ModelPtr Compile(const char* filename, const mjVFS* vfs, const std::string& name) {
  InstallMujocoHandlers();
  char error[kErrorSize] = "";
  ModelPtr model(mj_loadXML(filename, vfs, error, kErrorSize));
  if (!model) {
    throw InputError(name + ": MuJoCo could not load the model: " +
                     (error[0] ? OneLine(error) : std::string("no message")));
  }
  // A model that loads may still carry a compiler warning in the error buffer.
  if (error[0]) warning_log.emplace_back(name + ": " + OneLine(error));
  return model;
}

// MuJoCo's virtual file system, emptied on every way out. mjVFS holds fixed arrays of about 2 MB:
// too big for the stack.
class VirtualFiles {
 public:
  VirtualFiles() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  ~VirtualFiles() { mj_deleteVFS(vfs_.get()); }
  VirtualFiles(const VirtualFiles&) = delete;
  VirtualFiles& operator=(const VirtualFiles&) = delete;

  void Add(const std::string& name, const std::string& text) {
    const int status =
        name.size() >= mjMAXVFSNAME
            ? 1
            : mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(text.size()));
    if (status == 2) {
      throw InputError(name + ": another model file has its name in MuJoCo's virtual file system");
    }
    if (status != 0) {
      throw InputError(name + ": cannot place the model text in MuJoCo's virtual file system");
    }
    std::memcpy(vfs_->filedata[mj_findFileVFS(vfs_.get(), name.c_str())], text.data(), text.size());
  }
  const mjVFS* get() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowOnError;
    mju_user_warning = RecordWarning;
  });
}

std::vector<std::string> TakeMujocoWarnings() {
  std::vector<std::string> taken;
  taken.swap(warning_log);
  return taken;
}

ModelPtr LoadModelFromString(const std::string& xml, const std::string& name) {
  return LoadModelFromMemory({{name, xml}}, name);
}

ModelPtr LoadModelFromMemory(const MjcfFiles& files, const std::string& main) {
  if (!files.count(main)) {
    throw std::invalid_argument("LoadModelFromMemory: '" + main + "' is not among the files");
  }
  VirtualFiles vfs;
  for (const auto& [name, text] : files) vfs.Add(name, text);
  return Compile(main.c_str(), vfs.get(), main);
}

ModelPtr LoadModelFromFile(const std::string& path) { return Compile(path.c_str(), nullptr, path); }

DataPtr MakeData(const mjModel& model) {
  InstallMujocoHandlers();
  DataPtr data(mj_makeData(&model));
  if (!data) throw MujocoError("mj_makeData failed");
  return data;
}

int RequireId(const mjModel& model, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0) throw std::out_of_range("the model has no object named '" + name + "'");
  return id;
}

synth::DualQuaterniond SitePose(const mjModel& model, const mjData& data, int site_id) {
  if (site_id < 0 || site_id >= model.nsite) {
    throw std::out_of_range("site id " + std::to_string(site_id) + " out of range [0, " +
                            std::to_string(model.nsite) + ")");
  }
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> rotation(data.site_xmat +
                                                                                9 * site_id);
  const Eigen::Map<const Eigen::Vector3d> position(data.site_xpos + 3 * site_id);
  return synth::DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond(Eigen::Matrix3d(rotation)).normalized(), position);
}

std::string MujocoVersionString() {
  const int v = mj_version();
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

}  // namespace humsynth::sim
