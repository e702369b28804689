#include "toml_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace sortlast::sim {

toml::table parse_toml_file(const std::string& file, const std::string& what) {
  if (!std::filesystem::exists(file))
    throw std::runtime_error(fmt::format("{}: no such {}", file, what));
  if (std::filesystem::is_directory(file))
    throw std::runtime_error(fmt::format("{}: is a directory, expected a {} (TOML)", file, what));
  if (!std::ifstream(file)) // toml++ would say "File could not be opened", without the reason
    throw std::runtime_error(
        fmt::format("{}: cannot read {}: {}", file, what, std::strerror(errno)));
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(
        fmt::format("{}:{}: {}", file, e.source().begin.line, e.description()));
  }
}

} // namespace sortlast::sim
