// What the program tests share: a folder with the tiny world (tests/app/program.hpp) and, on
// request, a database holding its taught map, taught once per test program and copied.
#pragma once

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/app/program.hpp"

namespace magellan::test {

class AppFixture {
 public:
  AppFixture() { write_file(world(), tiny_world()); }

  std::string file(const std::string& name) const { return dir_.file(name); }
  std::string world() const { return dir_.file("tiny.toml"); }

  // A copy of the tiny world's taught map at file(name).
  std::string taught_db(const std::string& name = "tiny.db") const {
    static const TempDir cache;
    static const std::string master = [] {
      const std::string w = cache.file("tiny.toml"), db = cache.file("tiny.db");
      write_file(w, tiny_world());
      const ProgramRun r = run_magellan({"teach", "--world", w, "--db", db, "--people", "off"});
      INFO(r.all());
      REQUIRE(r.exit_code == 0);
      return db;
    }();
    const std::string path = file(name);
    std::filesystem::copy_file(master, path, std::filesystem::copy_options::overwrite_existing);
    return path;
  }

 private:
  TempDir dir_;
};

}  // namespace magellan::test
