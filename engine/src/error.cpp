// Messages of the two error kinds; the format is what users grep for, so keep it stable.
#include "explora/error.h"

#include <fmt/format.h>

#include <utility>

namespace explora {

namespace {

// "FILE:LINE:COLUMN: key 'K' = 'V': RULE", dropping the location numbers when unknown and the
// key part when the error is not about one key
std::string input_message(const SourceLocation& where, const std::string& key, const std::string& value,
                          const std::string& rule) {
  std::string text = where.file;
  if (where.line > 0) text += fmt::format(":{}:{}", where.line, where.column);
  if (!text.empty()) text += ": ";
  if (!key.empty()) text += fmt::format("key '{}' = '{}': ", key, value);
  return text + rule;
}

}  // namespace

InputError::InputError(SourceLocation where, std::string key, std::string value, std::string rule)
    : std::runtime_error(input_message(where, key, value, rule)),
      where_(std::move(where)),
      key_(std::move(key)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

InputError::InputError(SourceLocation where, std::string message)
    : InputError(std::move(where), "", "", std::move(message)) {}

TrialFailure::TrialFailure(int step, std::string reason)
    : std::runtime_error(fmt::format("step {}: {}", step, reason)), step_(step), reason_(std::move(reason)) {}

}  // namespace explora
