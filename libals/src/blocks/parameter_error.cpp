#include "als/blocks/parameter_error.hpp"

#include <cmath>
#include <sstream>

namespace als {
namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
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

}  // namespace als
