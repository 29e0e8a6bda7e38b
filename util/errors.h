// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace nbv {

// Bad input in a file: the message names the file, and the line and field when known, e.g.
//   "scene/trajectory.csv:12: column 'tx_world_device': not a number: 'abc'".
class ParseError : public std::runtime_error {
 public:
  // line = 0 means "no particular line"; field may be empty.
  ParseError(const std::string& file,
             int64_t line,
             const std::string& field,
             const std::string& what)
      : std::runtime_error(Format(file, line, field, what)),
        file_(file),
        line_(line),
        field_(field) {}
  ParseError(const std::string& file, const std::string& what) : ParseError(file, 0, "", what) {}

  const std::string& file() const { return file_; }
  int64_t line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  static std::string Format(const std::string& file,
                            int64_t line,
                            const std::string& field,
                            const std::string& what) {
    std::string message = file;
    if (line > 0) message += ":" + std::to_string(line);
    message += ": ";
    if (!field.empty()) message += field + ": ";
    return message + what;
  }

  std::string file_;
  int64_t line_;
  std::string field_;
};

// A configuration value that breaks a rule, e.g.
//   "OracleOptions::num_threads = 0; violated: num_threads >= 1".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failed operating-system or library call (write, rename, fork, an Embree device, a PNG
// encoder): the message names the call and the path or object it was for, e.g.
//   "out/store/shards/000001.tar: cannot write tar member x.npy: No space left on device".
class SystemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace nbv
