#include "sim/model/toml_file.hpp"

#include "compositing/near_names.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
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

void raise_runtime_error(const std::string& message) {
  throw std::runtime_error(message);
}

double TomlReader::positive(const std::string& key, bool required) {
  const toml::node* n = node(key);
  if (!n) {
    if (required) fail(nullptr, key, "missing (a positive number)");
    return 0.0;
  }
  if (!n->is_number() || !(*n->value<double>() > 0.0) || !std::isfinite(*n->value<double>()))
    fail(n, key, "expected a positive number");
  return *n->value<double>();
}

double TomlReader::non_negative(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return 0.0;
  if (!n->is_number() || !(*n->value<double>() >= 0.0) || !std::isfinite(*n->value<double>()))
    fail(n, key, "expected a number >= 0");
  return *n->value<double>();
}

namespace {
// "unknown key", and the known key it is nearest to when one is within two edits
std::string unknown_key(const std::string& key, const std::vector<std::string>& known) {
  const std::string nearest = nearest_name(key, known);
  return nearest.empty() ? std::string("unknown key")
                         : fmt::format("unknown key: did you mean {}?", nearest);
}
} // namespace

void TomlReader::reject_unknown() const {
  reject_unknown(std::vector<std::string>(seen_.begin(), seen_.end()));
}

void TomlReader::reject_unknown(const std::vector<std::string>& known) const {
  for (auto&& [k, v] : table_)
    if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
      fail_at(v.source().begin.line, std::string(k.str()),
              unknown_key(std::string(k.str()), known));
}

} // namespace sortlast::sim
