// `map import --replace` takes only a grid the controller accepts: a wrong size, scale or
// origin is refused before the usable grid it would replace is touched.
#include <catch2/catch.hpp>

#include <string>

#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

std::string replaced(std::string text, const std::string& key, const std::string& line) {
  const std::size_t at = text.find(key);
  REQUIRE(at != std::string::npos);
  text.replace(at, text.find('\n', at) - at, line);
  return text;
}

TEST_CASE("map import --replace refuses grids the controller would refuse, leaving the map usable",
          "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  const std::string yaml = f.file("shop.yaml"), pgm = f.file("shop.pgm");
  REQUIRE(run_magellan({"map", "export", "--db", db, "--room", "shop", "--out", yaml}).exit_code == 0);
  const std::string exported_yaml = file_text(yaml), exported_pgm = file_text(pgm);

  auto import = [&](const std::string& in) {
    return run_magellan({"map", "import", "--db", db, "--room", "shop", "--in", in, "--replace"});
  };
  SECTION("a cell of 1000 m") {
    write_file(f.file("coarse.yaml"), replaced(exported_yaml, "resolution:", "resolution: 1000"));
    write_file(f.file("coarse.pgm"), exported_pgm);
    write_file(f.file("coarse.yaml"), replaced(file_text(f.file("coarse.yaml")), "image:", "image: coarse.pgm"));
    const ProgramRun r = import(f.file("coarse.yaml"));
    INFO(r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("cannot be a room grid") && Catch::Contains("1000 m"));
  }
  SECTION("40 x 30 cells") {
    std::string small = "P5\n40 30\n255\n" + std::string(40 * 30, static_cast<char>(254));
    write_file(f.file("small.pgm"), small);
    write_file(f.file("small.yaml"), replaced(exported_yaml, "image:", "image: small.pgm"));
    const ProgramRun r = import(f.file("small.yaml"));
    INFO(r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("40 x 30 cells"));
  }
  SECTION("an origin at 1e308 m") {
    write_file(f.file("far.pgm"), exported_pgm);
    write_file(f.file("far.yaml"),
               replaced(replaced(exported_yaml, "image:", "image: far.pgm"), "origin:", "origin: [1e308, 0, 0]"));
    const ProgramRun r = import(f.file("far.yaml"));
    INFO(r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("far.yaml"));
  }
  // The stored grid is as it was, and the database passes its check.
  const ProgramRun check = run_magellan({"db", "check", "--db", db});
  INFO(check.all());
  CHECK(check.exit_code == 0);
  REQUIRE(run_magellan({"map", "export", "--db", db, "--room", "shop", "--out", f.file("again.yaml")}).exit_code == 0);
  CHECK(file_text(f.file("again.pgm")) == exported_pgm);
}

TEST_CASE("map import --replace takes back an exported room grid", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  const std::string yaml = f.file("shop.yaml");
  REQUIRE(run_magellan({"map", "export", "--db", db, "--room", "shop", "--out", yaml}).exit_code == 0);
  const ProgramRun r = run_magellan({"map", "import", "--db", db, "--room", "shop", "--in", yaml, "--replace"});
  INFO(r.all());
  CHECK(r.exit_code == 0);
  CHECK(run_magellan({"db", "check", "--db", db}).exit_code == 0);
  const ProgramRun rec = run_magellan({"recognize", "--world", f.world(), "--db", db, "--trials", "1", "--people", "off"});
  INFO(rec.all());
  CHECK(rec.exit_code == 0);
  CHECK_THAT(rec.out, Catch::Contains("loaded the taught map"));
}

}  // namespace
}  // namespace magellan::test
