// The error every storage operation throws: which file and what went wrong, in words a user
// can act on ("newer schema", "not a database", "checksum mismatch in grid 12 (place 'lab')").
#pragma once

#include <stdexcept>
#include <string>

namespace magellan::storage {

class StorageError : public std::runtime_error {
 public:
  StorageError(const std::string& file, const std::string& what)
      : std::runtime_error(file + ": " + what), file_(file) {}

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace magellan::storage
