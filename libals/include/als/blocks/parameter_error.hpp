#pragma once
// Validation of a block's Params: one helper so that every block reports a bad
// value the same way, naming the field, the value and the allowed range.

#include <stdexcept>
#include <string>
#include <string_view>

namespace als {

//! Thrown by a Params::validate() (never by a step): field is the Params
//! member's name, so the configuration layer can prefix its TOML section.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string field, double value, std::string allowed);
  const std::string& field() const noexcept { return field_; }
  double value() const noexcept { return value_; }
  const std::string& allowed() const noexcept { return allowed_; }

 private:
  std::string field_;
  double value_;
  std::string allowed_;
};

//! Throws ParameterError unless lo < value < hi (NaN fails).
void require_open(std::string_view field, double value, double lo, double hi);
//! Throws ParameterError unless lo <= value <= hi (NaN fails).
void require_closed(std::string_view field, double value, double lo, double hi);
//! Throws ParameterError unless lo < value <= hi (NaN fails).
void require_open_closed(std::string_view field, double value, double lo, double hi);
//! Throws ParameterError unless the value is finite.
void require_finite(std::string_view field, double value);

}  // namespace als
