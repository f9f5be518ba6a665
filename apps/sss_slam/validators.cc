#include <charconv>
#include <cmath>
#include <string>

#include "commands.h"

namespace sss::app {
namespace {

// `value` as a finite number, all of it; NaN when it is not one.
double FiniteNumber(const std::string& value) {
  double number = 0.0;
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, number);
  return ec == std::errc() && ptr == end && std::isfinite(number) ? number : std::nan("");
}

CLI::Validator NumberAtLeast(double minimum, bool inclusive, const std::string& name) {
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        const double number = FiniteNumber(value);
        if (!std::isfinite(number) || (inclusive ? number < minimum : number <= minimum))
          return "expected a number " + std::string(inclusive ? ">= " : "> ") +
                 std::to_string(static_cast<int>(minimum)) + ", got '" + value + "'";
        return "";
      },
      name);
}

}  // namespace

const CLI::Validator& Fraction() {
  static const CLI::Validator validator(
      [](std::string& value) -> std::string {
        const double number = FiniteNumber(value);
        if (!(number >= 0.0 && number <= 1.0))
          return "expected a fraction in [0, 1], got '" + value + "'";
        return "";
      },
      "FRACTION");
  return validator;
}

const CLI::Validator& PositiveNumber() {
  static const CLI::Validator validator = NumberAtLeast(0.0, false, "POSITIVE");
  return validator;
}

const CLI::Validator& NonNegativeNumber() {
  static const CLI::Validator validator = NumberAtLeast(0.0, true, "NON-NEGATIVE");
  return validator;
}

}  // namespace sss::app
