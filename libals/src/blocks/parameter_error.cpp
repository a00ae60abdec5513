#include "als/blocks/parameter_error.hpp"

#include <charconv>
#include <cmath>

namespace als {
namespace {

// The shortest text that reads back to the same double: 0.05, not 0.05000000000000000277.
std::string format_number(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string message(const std::string& field, double value, const std::string& allowed) {
  return field + " = " + format_number(value) + " is out of range: expected " + allowed;
}

}  // namespace

ParameterError::ParameterError(std::string field, double value, std::string allowed)
    : std::invalid_argument(message(field, value, allowed)),
      field_(std::move(field)),
      value_(value),
      allowed_(std::move(allowed)) {}

void require_open(std::string_view field, double value, double lo, double hi) {
  if (!(value > lo && value < hi))
    throw ParameterError(std::string(field), value,
                         "a value in (" + format_number(lo) + ", " + format_number(hi) + ")");
}

void require_closed(std::string_view field, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw ParameterError(std::string(field), value,
                         "a value in [" + format_number(lo) + ", " + format_number(hi) + "]");
}

void require_open_closed(std::string_view field, double value, double lo, double hi) {
  if (!(value > lo && value <= hi))
    throw ParameterError(std::string(field), value,
                         "a value in (" + format_number(lo) + ", " + format_number(hi) + "]");
}

void require_finite(std::string_view field, double value) {
  if (!std::isfinite(value)) throw ParameterError(std::string(field), value, "a finite value");
}

}  // namespace als
