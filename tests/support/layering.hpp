// The layering check: every `#include "..."` of the repository's sources against the table of
// allowed edges in docs/architecture.md (the fenced block marked `layers`).
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace magellan::test {

// folder -> folders it may include directly.
using LayerTable = std::map<std::string, std::set<std::string>>;

// Parses the `layers` block of a Markdown document; throws std::runtime_error when there is
// none or a line is malformed.
LayerTable parse_layers(const std::string& markdown);

// The folder of the table a repository path falls under (the longest key that is a prefix
// of its directory), or "" when none.
std::string layer_of(const LayerTable& table, const std::string& path);

struct LayerViolation {
  std::string file;  // repository path
  int line = 0;
  std::string include;
  std::string why;
};

// Scans every .cpp and .hpp under the given top folders of root.
std::vector<LayerViolation> check_layers(const LayerTable& table, const std::filesystem::path& root,
                                         const std::vector<std::string>& top_folders);

}  // namespace magellan::test
