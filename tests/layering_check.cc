// The layering check: every #include "..." of the product must name a header of the file's own
// stage or of a stage on a lower level, and each stage's CMakeLists.txt must link (DEPS) every
// stage it includes. The tests are held to the same levels: a test under tests/<stage folder>/
// may include its stage, its peers and lower levels, never a stage above; a helper of
// tests/support/ counts as the highest stage it includes. The levels come from the command line,
// bottom first, one argument per level with its stages separated by spaces (CMake passes
// GEARSIM_LAYERS).
//
//   layering_check ROOT "sim/core" "controllers models render" "sim/scenario" ...
//
// Prints one line per violation, "file:line: ...", and exits 1 if there is any; 0 otherwise.
// Standalone on purpose: it must not share code with what it checks.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Stage {
  std::string folder;  // e.g. "sim/run"
  int level = 0;
};

std::vector<Stage> ParseLevels(int argc, char** argv) {
  std::vector<Stage> stages;
  for (int i = 2; i < argc; ++i) {
    std::istringstream words(argv[i]);
    for (std::string folder; words >> folder;) stages.push_back({folder, i - 2});
  }
  return stages;
}

// The stage whose folder is the longest prefix of `path` ("sim/core/x.h" is sim/core, not sim).
std::optional<Stage> StageOf(const std::vector<Stage>& stages, const std::string& path) {
  std::optional<Stage> best;
  for (const Stage& s : stages) {
    if (path.rfind(s.folder + "/", 0) == 0 && (!best || s.folder.size() > best->folder.size())) {
      best = s;
    }
  }
  return best;
}

// "sim/run" is linked as gearsim_run, "controllers" as gearsim_controllers.
std::string TargetOf(const Stage& stage) {
  return "gearsim_" + fs::path(stage.folder).filename().string();
}

// Every gearsim_<name> token of a CMakeLists.txt. (Parsed by hand: std::regex trips GCC 12's
// -Wmaybe-uninitialized under the sanitizers.)
std::set<std::string> LinkedTargets(const fs::path& cmake_file) {
  std::set<std::string> targets;
  std::ifstream in(cmake_file);
  const std::string prefix = "gearsim_";
  for (std::string line; std::getline(in, line);) {
    for (std::size_t at = line.find(prefix); at != std::string::npos;
         at = line.find(prefix, at + 1)) {
      std::size_t end = at + prefix.size();
      while (end < line.size() &&
             (std::islower(static_cast<unsigned char>(line[end])) || line[end] == '_')) {
        ++end;
      }
      targets.insert(line.substr(at, end - at));
    }
  }
  return targets;
}

// The path of a line's #include "...", if it has one (system includes <...> are not ours).
std::optional<std::string> QuotedInclude(const std::string& line) {
  std::size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return std::nullopt;
  i = line.find_first_not_of(" \t", i + 1);
  const std::string keyword = "include";
  if (i == std::string::npos || line.compare(i, keyword.size(), keyword) != 0) return std::nullopt;
  i = line.find_first_not_of(" \t", i + keyword.size());
  if (i == std::string::npos || line[i] != '"') return std::nullopt;
  const std::size_t end = line.find('"', i + 1);
  if (end == std::string::npos) return std::nullopt;
  return line.substr(i + 1, end - i - 1);
}

// The .h and .cc files under `dir`, sorted.
std::vector<fs::path> SourcesUnder(const fs::path& dir) {
  std::vector<fs::path> sources;
  if (!fs::is_directory(dir)) return sources;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".h" || ext == ".cc")) sources.push_back(entry.path());
  }
  std::sort(sources.begin(), sources.end());
  return sources;
}

// The quoted includes of a file, with their line numbers.
std::vector<std::pair<int, std::string>> IncludesOf(const fs::path& file) {
  std::vector<std::pair<int, std::string>> found;
  std::ifstream in(file);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (const std::optional<std::string> included = QuotedInclude(line)) {
      found.emplace_back(number, *included);
    }
  }
  return found;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: layering_check ROOT LEVEL...\n";
    return 2;
  }
  const fs::path root = argv[1];
  const std::vector<Stage> stages = ParseLevels(argc, argv);
  int violations = 0, files = 0, includes = 0;
  // Stage folder -> the stages its files include, with one place each for the message.
  std::map<std::string, std::map<std::string, std::string>> used;
  auto report = [&](const std::string& where, const std::string& what) {
    std::cout << where << ": " << what << "\n";
    ++violations;
  };
  std::set<std::string> top_folders;
  for (const Stage& s : stages) top_folders.insert(fs::path(s.folder).begin()->string());
  std::vector<fs::path> sources;
  for (const std::string& top : top_folders) {
    for (const fs::path& file : SourcesUnder(root / top)) sources.push_back(file);
  }
  std::sort(sources.begin(), sources.end());
  for (const fs::path& file : sources) {
    const std::string relative = fs::relative(file, root).generic_string();
    const std::optional<Stage> own = StageOf(stages, relative);
    if (!own) {
      report(relative + ":1", "is in no stage of GEARSIM_LAYERS (move it into one)");
      continue;
    }
    ++files;
    for (const auto& [number, target] : IncludesOf(file)) {
      ++includes;
      const std::string where = relative + ":" + std::to_string(number);
      const std::optional<Stage> theirs = StageOf(stages, target);
      if (!theirs) {
        report(where, "includes \"" + target + "\", which is in no stage");
        continue;
      }
      if (theirs->folder == own->folder) continue;
      if (theirs->level >= own->level) {
        report(where, "includes \"" + target + "\" of stage " + theirs->folder + " (level " +
                          std::to_string(theirs->level) + ") from stage " + own->folder +
                          " (level " + std::to_string(own->level) +
                          "): a stage may include only stages on lower levels");
        continue;
      }
      used[own->folder].try_emplace(theirs->folder, where);
    }
  }
  for (const auto& [folder, includes_of] : used) {
    const fs::path cmake = root / folder / "CMakeLists.txt";
    const std::set<std::string> linked = LinkedTargets(cmake);
    for (const auto& [dependency, where] : includes_of) {
      const Stage stage = *StageOf(stages, dependency + "/x");
      if (!linked.count(TargetOf(stage))) {
        report(where, "includes stage " + dependency + " but " + folder +
                          "/CMakeLists.txt does not link " + TargetOf(stage));
      }
    }
  }
  // The tests: each under the stage of its folder; a support helper at its highest include.
  auto highest = [&](const fs::path& helper) {
    std::optional<Stage> top;
    for (const auto& [number, target] : IncludesOf(helper)) {
      const std::optional<Stage> s = StageOf(stages, target);
      if (s && (!top || s->level > top->level)) top = s;
    }
    return top;
  };
  for (const fs::path& file : SourcesUnder(root / "tests")) {
    const std::string relative = fs::relative(file, root).generic_string();
    const std::optional<Stage> own = StageOf(stages, relative.substr(std::string("tests/").size()));
    if (!own) continue;  // tests/support, the layering check itself, data
    ++files;
    for (const auto& [number, target] : IncludesOf(file)) {
      ++includes;
      const std::string where = relative + ":" + std::to_string(number);
      std::optional<Stage> theirs = StageOf(stages, target);
      std::string via;
      if (!theirs && target.rfind("tests/support/", 0) == 0) {
        theirs = highest(root / target);
        via = " (through " + target + ")";
      }
      // A test may use its stage's peers (a controller checked on a model's plant): never above.
      if (!theirs || theirs->level <= own->level) continue;
      report(where, "includes stage " + theirs->folder + " (level " +
                        std::to_string(theirs->level) + ")" + via + " from a test of stage " +
                        own->folder + " (level " + std::to_string(own->level) +
                        "): a test may include only its stage's level and lower ones");
    }
  }
  std::cout << files << " files, " << includes << " includes, " << violations
            << " layering violation(s)\n";
  return violations == 0 ? 0 : 1;
}
