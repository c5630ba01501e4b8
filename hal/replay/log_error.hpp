// What a replay log reader throws when a log cannot be read: the file, the record (the
// header, or tick record N counted from 0) with its byte offset, and the problem in words.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace magellan::hal::replay {

class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace magellan::hal::replay
