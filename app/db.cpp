// `magellan db check`: reports what is wrong with a database file (docs/storage.md) as a
// short table, and fails (exit code 1) when anything is.
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "host/report.hpp"
#include "storage/checker.hpp"

namespace magellan::app {

namespace {

struct CheckArgs {
  std::string db;
  std::string json;
};

void run_check(const CheckArgs& a) {
  check_files({{"--db", a.db}}, {{"--json", a.json}});
  const storage::CheckReport report = storage::check_database(a.db);
  std::cout << "magellan db check: " << a.db << "\n\n";
  host::Table t({"check", "status", "result"});
  for (const auto& item : report.items) t.row({item.check, item.ok ? "ok" : "FAULT", item.detail});
  std::cout << t.render();
  if (!report.faults.empty()) {
    std::cout << '\n';
    for (const std::string& f : report.faults) std::cout << "fault: " << f << '\n';
  }
  if (!a.json.empty()) {
    toml::array items;
    for (const auto& item : report.items)
      items.push_back(toml::table{{"check", item.check}, {"ok", item.ok}, {"result", item.detail}});
    toml::array faults;
    for (const std::string& f : report.faults) faults.push_back(f);
    host::write_json(a.json, toml::table{{"db", a.db},
                                   {"ok", report.ok()},
                                   {"checks", std::move(items)},
                                   {"faults", std::move(faults)}});
    std::cout << "\nwrote " << a.json << '\n';
  }
  if (!report.ok())
    throw std::runtime_error(a.db + ": " + std::to_string(report.faults.size()) +
                             (report.faults.size() == 1 ? " fault" : " faults") + " found");
}

}  // namespace

void add_db_command(CLI::App& app) {
  CLI::App* db = app.add_subcommand("db", "Inspect the SQLite database of maps, networks and runs.");
  db->require_subcommand(1);
  auto args = std::make_shared<CheckArgs>();
  CLI::App* check = db->add_subcommand(
      "check",
      "Check a database: SQLite integrity, schema version, grid checksums and references\n"
      "between rooms, places, grids and links. Exit code 1 on any fault.");
  check->add_option("--db", args->db, "Database file")->required();
  check->add_option("--json", args->json, "Also write the findings as JSON to this file");
  check->callback([args] { run_check(*args); });
}

}  // namespace magellan::app
