// The error every configuration and world parser throws: where (file:line) and what.
#pragma once

#include <stdexcept>
#include <string>

#include "hal/io/text_format.hpp"

namespace magellan::hal::io {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(format(file, line, what)), file_(file), line_(line), message_(what) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when the fault has no single line
  const std::string& message() const { return message_; }  // what, without file and line

 private:
  // Messages quote what files hold (names, values): control characters and bytes that are
  // not UTF-8 are shown escaped, so no message can play tricks on a terminal.
  static std::string format(const std::string& file, int line, const std::string& what) {
    const std::string w = printable(what, std::string::npos);
    const std::string f = printable(file, std::string::npos);
    return line > 0 ? f + ":" + std::to_string(line) + ": " + w : f + ": " + w;
  }
  std::string file_;
  int line_;
  std::string message_;
};

}  // namespace magellan::hal::io
