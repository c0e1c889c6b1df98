// ConfigError: a configuration file that cannot be read, is not valid TOML, or does not describe
// a valid arm. what() locates the problem as "<file>:<line>: <key>: <message>", leaving out the
// line and the key when there is none (a file that cannot be opened has neither; a TOML syntax
// error has no key), e.g.
//   examples/arms/x.toml:7: arm.joint_bounds.alpha: lower bound 0.6 is above upper bound 0.5
#pragma once

#include <stdexcept>
#include <string>

namespace rmpc::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, std::string message);

  // The file as named to the loader (the source name given to parse_arm_config).
  const std::string& file() const noexcept { return file_; }
  // 1-based line of the offending key or value; 0 when there is none.
  int line() const noexcept { return line_; }
  // Dotted key path, e.g. "arm.joint_bounds.alpha" or "arm.link_lengths[0]"; empty when the
  // error is not about one key.
  const std::string& key() const noexcept { return key_; }
  // What is wrong, without the location.
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

}  // namespace rmpc::config
