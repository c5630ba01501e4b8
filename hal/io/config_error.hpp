// The error every configuration and world parser throws: where (file:line) and what.
#pragma once

#include <stdexcept>
#include <string>

namespace magellan::hal::io {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(format(file, line, what)), file_(file), line_(line) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when the fault has no single line

 private:
  static std::string format(const std::string& file, int line, const std::string& what) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + what : file + ": " + what;
  }
  std::string file_;
  int line_;
};

}  // namespace magellan::hal::io
