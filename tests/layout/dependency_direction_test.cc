// The architecture as the code has it: which module may include which, and inside synth which
// role folder may include which (docs/layout.md draws both). An include that points the other
// way fails here, naming the file, the line and the header, before it turns into a cycle.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace humsynth {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = HUMSYNTH_SOURCE_DIR;

// What each synth role may include besides itself: everything below it, spelled out rather
// than derived, so that a new edge is a visible change to this table and to docs/layout.md.
const std::map<std::string, std::set<std::string>>& RoleMayInclude() {
  static const std::map<std::string, std::set<std::string>> allowed = {
      {"base", {}},
      {"math", {"base"}},
      {"model", {"base", "math"}},
      {"io", {"base", "math", "model"}},
      {"framing", {"base", "math", "model"}},
      {"capture", {"base", "math", "model", "framing"}},
      {"synthesis", {"base", "math", "model"}},
      {"analysis", {"base", "math", "model", "synthesis"}},
      {"synthetic", {"base", "math", "model", "io", "framing", "capture"}},
  };
  return allowed;
}

// Which modules' headers each module may include besides its own.
const std::map<std::string, std::set<std::string>>& ModuleMayInclude() {
  static const std::map<std::string, std::set<std::string>> allowed = {
      {"synth", {}},
      {"mjcf_export", {"synth"}},
      {"sim", {"synth", "mjcf_export"}},
      {"report", {}},
  };
  return allowed;
}

struct Include {
  fs::path file;
  int line = 0;
  std::string header;
};

// Plain string scanning rather than std::regex: GCC 12 warns falsely inside <regex> under the
// sanitizers' -O1, and the include lines here are simple.
std::vector<Include> IncludesOf(const fs::path& file) {
  std::vector<Include> found;
  std::ifstream in(file);
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const std::size_t hash = text.find_first_not_of(" \t");
    if (hash == std::string::npos || text[hash] != '#') continue;
    const std::size_t word = text.find_first_not_of(" \t", hash + 1);
    if (word == std::string::npos || text.compare(word, 7, "include") != 0) continue;
    const std::size_t open = text.find_first_of("<\"", word + 7);
    if (open == std::string::npos) continue;
    const std::size_t close = text.find(text[open] == '<' ? '>' : '"', open + 1);
    if (close == std::string::npos) continue;
    found.push_back({file, line, text.substr(open + 1, close - open - 1)});
  }
  return found;
}

// The first folder of `header` after `prefix`, or empty when it does not start so.
std::string FolderAfter(const std::string& header, const std::string& prefix) {
  if (header.compare(0, prefix.size(), prefix) != 0) return {};
  const std::size_t slash = header.find('/', prefix.size());
  return slash == std::string::npos ? std::string()
                                    : header.substr(prefix.size(), slash - prefix.size());
}

std::vector<fs::path> SourcesUnder(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".h" || ext == ".cc" || ext == ".in")) {
      files.push_back(entry.path());
    }
  }
  return files;
}

std::string Where(const Include& include) {
  return fs::relative(include.file, kSource).string() + ":" + std::to_string(include.line) +
         " includes " + include.header;
}

// The role of a file of synth: the folder under synth/include/humsynth/synth or synth/src.
std::string RoleOf(const fs::path& file) {
  const fs::path relative = fs::relative(file, kSource / "synth");
  auto it = relative.begin();
  if (*it == "include")
    std::advance(it, 3);  // include/humsynth/synth/<role>
  else
    ++it;  // src/<role>
  return it == relative.end() ? std::string() : it->string();
}

// The role a synth include names: <humsynth/synth/ROLE/x.h> or "ROLE/internal/x.h".
std::string RoleNamed(const std::string& header) {
  const std::string pub = FolderAfter(header, "humsynth/synth/");
  if (!pub.empty()) return pub;
  const std::size_t slash = header.find('/');
  if (slash != std::string::npos && header.compare(slash, 10, "/internal/") == 0) {
    return header.substr(0, slash);
  }
  return {};
}

TEST(DependencyDirection, EverySynthFileLivesInARoleFolder) {
  for (const fs::path& file : SourcesUnder(kSource / "synth")) {
    if (file.filename() == "CMakeLists.txt") continue;
    EXPECT_EQ(RoleMayInclude().count(RoleOf(file)), 1u)
        << fs::relative(file, kSource) << " is in no role folder of synth";
  }
}

TEST(DependencyDirection, SynthRolesIncludeOnlyTheRolesBelowThem) {
  int checked = 0;
  for (const fs::path& file : SourcesUnder(kSource / "synth")) {
    const std::string role = RoleOf(file);
    const auto allowed = RoleMayInclude().find(role);
    if (allowed == RoleMayInclude().end()) continue;  // reported by the test above
    for (const Include& include : IncludesOf(file)) {
      const std::string named = RoleNamed(include.header);
      if (named.empty() || named == role) continue;
      ++checked;
      EXPECT_EQ(allowed->second.count(named), 1u)
          << Where(include) << ": " << role << " may not depend on " << named;
    }
  }
  // The synth sources include other roles about ninety times; far fewer found means the scan or
  // the include spelling changed, not that the layout is clean.
  EXPECT_GT(checked, 50);
}

TEST(DependencyDirection, ModulesIncludeOnlyTheModulesBelowThem) {
  for (const auto& [module, allowed] : ModuleMayInclude()) {
    for (const fs::path& file : SourcesUnder(kSource / module)) {
      for (const Include& include : IncludesOf(file)) {
        // sim_render's headers live under humsynth/sim/ too; they are sim's to include.
        const std::string named = FolderAfter(include.header, "humsynth/");
        if (named.empty() || named == module) continue;
        EXPECT_EQ(allowed.count(named), 1u)
            << Where(include) << ": " << module << " may not depend on " << named;
      }
    }
  }
}

TEST(DependencyDirection, SynthTestsMirrorTheRoleFolders) {
  for (const auto& entry : fs::directory_iterator(kSource / "tests" / "synth")) {
    EXPECT_TRUE(entry.is_directory()) << entry.path().filename() << " is not in a role folder";
    if (entry.is_directory()) {
      EXPECT_EQ(RoleMayInclude().count(entry.path().filename().string()), 1u)
          << "tests/synth/" << entry.path().filename().string() << " names no role of synth";
    }
  }
}

}  // namespace
}  // namespace humsynth
