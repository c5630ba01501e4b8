// Runs (one execution of the program against the database) and the place recognition results
// of each run (docs/storage.md).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace magellan::storage {

class RunStore {
 public:
  explicit RunStore(Database& db) : db_(db) {}  // borrows db

  // Records a run and returns its id (also the id link events and results refer to).
  std::int64_t start_run(const RunRecord& run);
  std::optional<RunRecord> read_run(std::int64_t id);
  std::vector<RunRecord> read_runs();  // oldest first

  // The run must exist; an empty place means none was found.
  void add_recognition(const RecognitionRecord& result);
  std::vector<RecognitionRecord> read_recognitions(std::int64_t run_id);  // by tick

 private:
  Database& db_;
};

}  // namespace magellan::storage
