#include "commands.hpp"

#include "schedule.hpp"

#include <string>

namespace sortlast::cli {

CLI::Validator power_of_two() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        try {
          if (is_power_of_two(std::stoll(value))) return {};
        } catch (const std::exception&) {
        }
        return "binary swap needs a power of two, got " + value;
      },
      "POWER_OF_TWO");
}

} // namespace sortlast::cli
