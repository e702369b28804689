#include "sim/model/toml_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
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

std::optional<std::pair<double, double>> read_interval(const toml::node& node, bool zero_allowed) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 2) return std::nullopt;
  const auto number = [&](std::size_t i) -> std::optional<double> {
    const std::optional<double> v = (*a)[i].is_number() ? (*a)[i].value<double>() : std::nullopt;
    if (!v || !std::isfinite(*v) || *v < 0.0 || (*v == 0.0 && !zero_allowed)) return std::nullopt;
    return v;
  };
  const auto low = number(0), high = number(1);
  if (!low || !high || !(*low <= *high)) return std::nullopt;
  return std::pair{*low, *high};
}

double positive(const toml::table& t, const std::string& file, const char* section, const char* key,
                bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required)
      throw std::runtime_error(fmt::format("{}:{}: {}.{}: missing (a positive number)", file,
                                           t.source().begin.line, section, key));
    return 0.0;
  }
  // finite: an infinite rate would reach SimGrid, which aborts on it after the rendering
  if (!n->is_number() || !(*n->value<double>() > 0.0) || !std::isfinite(*n->value<double>()))
    throw std::runtime_error(fmt::format("{}:{}: {}.{}: expected a positive number", file,
                                         n->source().begin.line, section, key));
  return *n->value<double>();
}

void reject_unknown(const toml::table& t, const std::string& file, const char* section,
                    const std::vector<std::string>& known) {
  for (auto&& [k, v] : t)
    if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end()) {
      // a key patched in by a sweep has no line in this file (its own file names it)
      const auto line = v.source().begin.line;
      throw std::runtime_error(
          fmt::format("{}{}: {}{}: unknown key", file, line ? fmt::format(":{}", line) : "",
                      std::string(section) == "(top)" ? "" : std::string(section) + ".", k.str()));
    }
}
int line_of(const toml::table& t, const char* key) {
  const toml::node* n = t.get(key);
  return static_cast<int>((n ? n->source() : t.source()).begin.line);
}

} // namespace sortlast::sim
