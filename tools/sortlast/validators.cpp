#include "tools/sortlast/commands.hpp"

#include "compositing/method.hpp"
#include "compositing/schedule.hpp"

#include <limits>
#include <stdexcept>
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

CLI::Validator view_index() {
  return CLI::Range(0, std::numeric_limits<int>::max()).name("VIEW");
}

CLI::Validator method_name() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        try {
          method_by_name(value);
          return {};
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
      },
      "METHOD");
}

} // namespace sortlast::cli
