#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "tests/support/layering.hpp"
#include "tests/support/temp_dir.hpp"

using namespace magellan;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const std::vector<std::string> kTops = {"hal", "controller", "storage", "host", "app", "console", "tests", "bench", "fuzz"};

}  // namespace

TEST_CASE("every include of the repository follows the layers of docs/architecture.md", "[unit]") {
  const std::filesystem::path root = MAGELLAN_SOURCE_DIR;
  const test::LayerTable table = test::parse_layers(read(root / "docs/architecture.md"));
  REQUIRE(table.count("controller/core"));
  const auto violations = test::check_layers(table, root, kTops);
  for (const auto& v : violations) UNSCOPED_INFO(v.file << ":" << v.line << ": " << v.include << ": " << v.why);
  CHECK(violations.empty());
}

TEST_CASE("the layering check catches an include across a forbidden edge", "[unit]") {
  const test::LayerTable table = test::parse_layers(
      "text\n```layers\nhal:\nhal/sim: hal\ncontroller/base: hal\ncontroller/core: controller/base\n"
      "storage: controller/core\n```\n");
  const test::TempDir dir;
  const std::filesystem::path root = dir.path();
  write(root / "controller/core/ok.cpp", "#include \"controller/core/ok.hpp\"\n#include \"hal/frames.hpp\"\n");
  write(root / "controller/core/bad.cpp", "#include <vector>\n\n  #include \"hal/sim/simulator.hpp\"\n");
  write(root / "controller/base/upward.hpp", "#include \"storage/database.hpp\"\n");
  write(root / "controller/base/stray.hpp", "#include \"nowhere/x.hpp\"\n");
  const auto v = test::check_layers(table, root, {"controller"});
  REQUIRE(v.size() == 3);
  auto has = [&](const std::string& file, int line, const std::string& why) {
    for (const auto& x : v)
      if (x.file == file && x.line == line && x.why.find(why) != std::string::npos) return true;
    return false;
  };
  CHECK(has("controller/core/bad.cpp", 3, "controller/core may not include hal/sim"));
  CHECK(has("controller/base/upward.hpp", 1, "controller/base may not include storage"));
  CHECK(has("controller/base/stray.hpp", 1, "no folder"));
  // The closure: core reaches hal through base.
  CHECK(test::layer_of(table, "controller/core/ok.cpp") == "controller/core");
  CHECK(test::layer_of(table, "hal/sim/x/y.hpp") == "hal/sim");
}

TEST_CASE("a document without a layers block is an error, not an empty rule", "[unit]") {
  CHECK_THROWS_WITH(test::parse_layers("# nothing here\n"), Catch::Contains("no ```layers block"));
  CHECK_THROWS_WITH(test::parse_layers("```layers\nhal\n```\n"), Catch::Contains("expected 'folder"));
}
