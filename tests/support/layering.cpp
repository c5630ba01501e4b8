#include "tests/support/layering.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace magellan::test {

namespace fs = std::filesystem;

LayerTable parse_layers(const std::string& md) {
  std::istringstream in(md);
  std::string line;
  bool inside = false, found = false;
  LayerTable t;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!inside) {
      if (line == "```layers") inside = found = true;
      continue;
    }
    if (line == "```") break;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw std::runtime_error("docs/architecture.md:" + std::to_string(n) + ": expected 'folder: folders...'");
    std::istringstream deps(line.substr(colon + 1));
    std::set<std::string>& allowed = t[line.substr(0, colon)];
    for (std::string d; deps >> d;) allowed.insert(d);
  }
  if (!found) throw std::runtime_error("docs/architecture.md has no ```layers block");
  return t;
}

std::string layer_of(const LayerTable& t, const std::string& path) {
  const std::string dir = fs::path(path).parent_path().generic_string();
  std::string best;
  for (const auto& [folder, deps] : t)
    if ((dir == folder || dir.rfind(folder + "/", 0) == 0) && folder.size() > best.size()) best = folder;
  return best;
}

namespace {

std::set<std::string> closure(const LayerTable& t, const std::string& folder) {
  std::set<std::string> seen;
  std::vector<std::string> todo{folder};
  while (!todo.empty()) {
    const std::string f = todo.back();
    todo.pop_back();
    const auto it = t.find(f);
    if (it == t.end()) continue;
    for (const std::string& d : it->second)
      if (seen.insert(d).second) todo.push_back(d);
  }
  return seen;
}

}  // namespace

std::vector<LayerViolation> check_layers(const LayerTable& t, const fs::path& root,
                                         const std::vector<std::string>& tops) {
  static const std::regex include(R"(^\s*#\s*include\s+"([^"]+)\")");
  std::vector<LayerViolation> out;
  for (const std::string& top : tops) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const fs::path& p = entry.path();
      if (!entry.is_regular_file() || (p.extension() != ".cpp" && p.extension() != ".hpp")) continue;
      const std::string file = fs::relative(p, root).generic_string();
      const std::string from = layer_of(t, file);
      if (from.empty()) {
        out.push_back({file, 0, "", "the file lies in no folder of the layers table"});
        continue;
      }
      const std::set<std::string> allowed = closure(t, from);
      std::ifstream in(p);
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string inc = m[1];
        const std::string to = layer_of(t, inc);
        if (to.empty())
          out.push_back({file, n, inc, "includes a header of no folder of the layers table "
                                       "(includes are written from the repository root)"});
        else if (to != from && !allowed.count(to))
          out.push_back({file, n, inc, from + " may not include " + to});
      }
    }
  }
  return out;
}

}  // namespace magellan::test
