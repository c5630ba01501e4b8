// Checks every subcommand makes before it starts work: numbers that are numbers, seeds that
// are seeds, subcommand names that exist, and files that can be used as asked -- an output is
// never one of the inputs (it would be overwritten) and can be written, so a long run never
// fails at its end.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace magellan::app {

// A number in [lo, hi], refusing NaN in any spelling ("nan", "NaN", "-nan") and infinity
// (CLI::Range lets NaN through: every comparison with it is false).
CLI::Validator finite_in(double lo, double hi);

// A whole number from 0 to 2^64 - 1 (CLI11 would read "-5" as 2^64 - 5).
CLI::Validator seed_number();

// When argv names a subcommand that app (or the subcommand group before it) does not have,
// the message saying so and listing the ones it has; empty otherwise. CLI11 would only say
// "A subcommand is required".
std::string unknown_subcommand(const CLI::App& app, int argc, const char* const* argv);

// A file a subcommand reads or writes, as the user named it on the command line.
struct FileUse {
  std::string option;  // "--db"
  std::string path;    // empty: not given (skipped)
  // A database written through SQLite needs its folder writable too (-wal and -shm files).
  bool database = false;
};

// Throws std::runtime_error, before any work, when an output is the same file as an input or
// as another output (by device and inode when the files exist, by absolute path when they do
// not, so `x.db` and `./x.db` or a link to it are caught), or cannot be written: a directory,
// a file without write permission, a folder that is missing or cannot be written in.
void check_files(const std::vector<FileUse>& inputs, const std::vector<FileUse>& outputs);

// Why the file cannot be written as use says (see check_files), empty when it can.
std::string unwritable(const FileUse& use);

// `localize --adapt on` writes the adapted room grids back to db: refuses, before the run,
// a file that holds no whole taught map or cannot be written.
void check_adaptable_map(const std::string& db);

// The world file --world names, or empty for a built-in world's name.
std::string world_file(const std::string& world);

}  // namespace magellan::app
