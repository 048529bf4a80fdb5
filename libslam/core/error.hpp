#pragma once
// Errors for bad user input. Algorithmic outcomes (a registration that did not
// converge, a pair without overlap) are result fields, never exceptions.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace slam {

/// Bad input at a known place: "FILE:LINE: message" or "FILE: byte OFFSET: message".
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  static InputError at_line(const std::string& file, long line, const std::string& what) {
    return InputError(file + ":" + std::to_string(line) + ": " + what);
  }
  static InputError at_byte(const std::string& file, std::uint64_t offset,
                            const std::string& what) {
    return InputError(file + ": byte " + std::to_string(offset) + ": " + what);
  }
  static InputError in_file(const std::string& file, const std::string& what) {
    return InputError(file + ": " + what);
  }
};

/// Bad configuration: names the key ("registration.max_iterations: ...").
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& key, const std::string& what)
      : std::runtime_error("config key '" + key + "': " + what), key_(key) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace slam
