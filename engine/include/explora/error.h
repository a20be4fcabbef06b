// Error policy (docs/reliability.md in short):
//  - programmer bugs: assert() (on in Debug and RelWithDebInfo) and abort;
//  - bad user input (scenario, configuration, command line, database): InputError, whose message
//    names the file, line, column, key, value and the rule broken;
//  - numerical trouble inside a trial (NaN pose, diverged filter): TrialFailure, which ends that
//    trial as failed with its reason and step while a campaign goes on.
#pragma once

#include <stdexcept>
#include <string>

namespace explora {

/// Where in a user file a bad value sits; line and column are 1-based, 0 when unknown.
struct SourceLocation {
  std::string file;  ///< path as the user gave it, or "<text>" / "--set" for other sources
  int line = 0;
  int column = 0;
};

/// Bad user input. what() reads "FILE:LINE:COLUMN: key 'K' = 'V': RULE".
class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string key, std::string value, std::string rule);
  /// An error that is not about one key (an unreadable file, say).
  InputError(SourceLocation where, std::string message);

  const SourceLocation& where() const { return where_; }
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  SourceLocation where_;
  std::string key_;
  std::string value_;
  std::string rule_;
};

/// Numerical or runtime trouble that ends one trial as failed.
class TrialFailure : public std::runtime_error {
 public:
  TrialFailure(int step, std::string reason);
  int step() const { return step_; }
  const std::string& reason() const { return reason_; }

 private:
  int step_;
  std::string reason_;
};

}  // namespace explora
