// Nonsense on the command line gets a clear refusal, at once: numbers that are not numbers
// (NaN in every spelling, infinity, out of range), negative seeds, subcommands that do not
// exist. And what a run reports is what it ran.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

// A refusal is quick: a run that spins (NaN distance) hits the limit and fails the test.
void expect_option_refused(std::vector<std::string> args, const std::string& option,
                           const std::string& value, const std::string& words) {
  args.push_back(option);
  args.push_back(value);
  const ProgramRun r = run_magellan(args, 20);
  INFO(option << " " << value << ": " << r.all());
  CHECK_FALSE(r.timed_out);
  CHECK(r.exit_code != 0);
  CHECK(r.signal == 0);
  CHECK_THAT(r.err, Catch::Contains(option) && Catch::Contains(words));
}

TEST_CASE("numeric options refuse NaN in any spelling, infinity and values out of range", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  const std::vector<std::string> localize = {"localize", "--world", f.world(), "--db", db};
  const std::vector<std::string> sim = {"sim", "--world", f.world()};
  const std::vector<std::string> recognize = {"recognize", "--world", f.world(), "--db", db, "--trials", "2"};
  for (const char* nan : {"nan", "NaN", "NAN", "-nan", "+nan"}) {
    expect_option_refused(localize, "--distance", nan, "not a number");
    expect_option_refused(sim, "--seconds", nan, "not a number");
    expect_option_refused(recognize, "--offset", nan, "not a number");
  }
  for (const char* inf : {"inf", "-inf", "Infinity"}) {
    expect_option_refused(localize, "--distance", inf, "infinite");
    expect_option_refused(sim, "--seconds", inf, "infinite");
  }
  expect_option_refused(localize, "--distance", "1e300", "out of range");
  expect_option_refused(localize, "--distance", "0", "out of range");
  expect_option_refused(sim, "--seconds", "0.05", "out of range");
  expect_option_refused(recognize, "--offset", "-0.5", "out of range");
  expect_option_refused(localize, "--distance", "ten", "not a number");
}

TEST_CASE("a negative seed is refused, not wrapped to 2^64 - 5", "[integration]") {
  AppFixture f;
  for (const std::vector<std::string>& cmd : std::vector<std::vector<std::string>>{
           {"sim", "--world", f.world(), "--seconds", "1"},
           {"teach", "--world", f.world(), "--db", f.file("seed.db")},
           {"recognize", "--world", f.world(), "--db", f.file("none.db"), "--trials", "1"},
           {"localize", "--world", f.world(), "--db", f.file("none.db"), "--distance", "1"}})
    expect_option_refused(cmd, "--seed", "-5", "not a seed");
  const ProgramRun big = run_magellan({"sim", "--world", f.world(), "--seconds", "1", "--seed", "18446744073709551615"});
  INFO(big.all());
  CHECK(big.exit_code == 0);
  CHECK_THAT(big.out, Catch::Contains("seed 18446744073709551615"));
}

TEST_CASE("sim reports the time it simulated, to the control period", "[integration]") {
  AppFixture f;
  const ProgramRun r = run_magellan({"sim", "--world", f.world(), "--seconds", "0.1"});
  INFO(r.all());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains(", 0.1 s simulated"));
}

TEST_CASE("an unknown subcommand is named, with the ones there are", "[integration]") {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"bogus"}, {"db", "bogus"}, {"map", "bogus", "--db", "x"}}) {
    const ProgramRun r = run_magellan(args, 20);
    INFO(r.all());
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.err, Catch::Contains("unknown subcommand 'bogus'") && Catch::Contains("the subcommands are"));
  }
  const ProgramRun top = run_magellan({"bogus"});
  CHECK_THAT(top.err, Catch::Contains("sim") && Catch::Contains("teach") && Catch::Contains("localize"));
  const ProgramRun db = run_magellan({"db", "bogus"});
  CHECK_THAT(db.err, Catch::Contains("'magellan db'") && Catch::Contains("check"));
}

}  // namespace
}  // namespace magellan::test
