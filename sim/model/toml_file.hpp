#pragma once
// Reading a TOML data file (platforms, calibrations, topologies, scenarios, sweeps, reference
// tables) with the one error format the project uses: "FILE:LINE: SECTION.KEY: what".
#include <cstddef>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <type_traits>
#include <utility>
#include <vector>

namespace sortlast::sim {

// Throws std::runtime_error "FILE: no such <what>" or "FILE:LINE: <parser message>".
toml::table parse_toml_file(const std::string& file, const std::string& what);

// A [low, high] pair of finite numbers with low <= high, each > 0 (or >= 0 with zero_allowed);
// nullopt if `node` is anything else (the caller names the key and what it expected).
std::optional<std::pair<double, double>> read_interval(const toml::node& node, bool zero_allowed);

// The one form of a problem at a place in a file: "FILE:LINE: KEY: what".
inline std::string located(const std::string& file, std::size_t line, const std::string& key,
                           const std::string& what) {
  return fmt::format("{}:{}: {}: {}", file, line, key, what);
}

// Throws the error a file kind reports its problems with (the scenario and sweep readers throw
// app::ScenarioError, the others std::runtime_error); must not return.
using RaiseError = void (*)(const std::string& message);
[[noreturn]] void raise_runtime_error(const std::string& message);

// Reads one table of a file strictly: every value of the expected type, and (reject_unknown)
// no key that was not asked for. Every problem is one line "FILE:LINE: SECTION.KEY: what"
// (SECTION empty: "KEY"), at the line of the value, or of the table where the key is absent.
class TomlReader {
public:
  TomlReader(std::string file, const toml::table& table, std::string section,
             RaiseError raise = raise_runtime_error)
      : file_(std::move(file)), table_(table), section_(std::move(section)), raise_(raise) {}
  // A reader of a table inside this file (same file, same error), named `section`.
  TomlReader nested(const toml::table& table, std::string section) const {
    return TomlReader(file_, table, std::move(section), raise_);
  }

  // (A value a sweep patched in has line 0: the sweep's reader strips "FILE:LINE: " and names
  // the sweep file's line instead.)
  [[noreturn]] void fail(const toml::node* node, const std::string& key,
                         const std::string& what) const {
    raise(located(file_, node ? node->source().begin.line : table_.source().begin.line,
                  qualified(key), what));
  }
  // At a line, or without one where it is 0 (a key a sweep patched in has no line in this
  // file; the sweep names it): "FILE: SECTION.KEY: what".
  [[noreturn]] void fail_at(std::size_t line, const std::string& key,
                            const std::string& what) const {
    if (line == 0) raise(fmt::format("{}: {}: {}", file_, qualified(key), what));
    raise(located(file_, line, qualified(key), what));
  }
  // "FILE: what": a problem with the file as a whole.
  [[noreturn]] void fail_file(const std::string& what) const {
    raise(fmt::format("{}: {}", file_, what));
  }
  [[noreturn]] void raise(const std::string& message) const {
    raise_(message);
    throw std::logic_error("RaiseError returned: " + message); // unreachable by contract
  }
  std::string qualified(const std::string& key) const {
    return section_.empty() ? key : section_ + "." + key;
  }
  // The value of `key`, or nullptr; marks the key as known.
  const toml::node* node(const std::string& key) {
    seen_.insert(key);
    return table_.get(key);
  }
  // A value of type T (string, floating point: any number, integer type: an integer that T
  // holds), nullopt when absent; anything else fails with "expected <expected>".
  template <class T> std::optional<T> get(const std::string& key, const char* expected) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if constexpr (std::is_same_v<T, std::string>) {
      if (auto v = n->value<std::string>(); v && n->is_string()) return *v;
    } else if constexpr (std::is_floating_point_v<T>) {
      if (n->is_number()) return static_cast<T>(*n->value<double>());
    } else {
      if (n->is_integer()) return checked_integer<T>(n, key, expected);
    }
    fail(n, key, fmt::format("expected {}", expected));
  }
  // A list of at least min_len numbers of type T; empty when absent.
  template <class T>
  std::vector<T> get_list(const std::string& key, const char* expected, std::size_t min_len) {
    const toml::node* n = node(key);
    if (!n) return {};
    const toml::array* arr = n->as_array();
    if (!arr || arr->size() < min_len) fail(n, key, fmt::format("expected {}", expected));
    std::vector<T> out;
    for (const toml::node& e : *arr) {
      if constexpr (std::is_floating_point_v<T>) {
        if (!e.is_number()) fail(&e, key, fmt::format("expected {}", expected));
        out.push_back(static_cast<T>(*e.value<double>()));
      } else {
        if (!e.is_integer()) fail(&e, key, fmt::format("expected {}", expected));
        out.push_back(checked_integer<T>(&e, key, expected));
      }
    }
    return out;
  }
  // A table, nullptr when absent.
  const toml::table* subtable(const std::string& key) {
    const toml::node* n = node(key);
    if (n && !n->is_table()) fail(n, key, "expected a table");
    return n ? n->as_table() : nullptr;
  }
  // A positive finite number ("missing (a positive number)" when required and absent, else 0):
  // an infinite rate would reach SimGrid, which aborts on it after the rendering.
  double positive(const std::string& key, bool required = true);
  // A finite number >= 0; 0 when absent.
  double non_negative(const std::string& key);

  // Call last: a key not asked for (node, get, ...) is an unknown key.
  void reject_unknown() const;
  // Refuses any key not in `known`.
  void reject_unknown(const std::vector<std::string>& known) const;

  const std::string& file() const { return file_; }
  const toml::table& table() const { return table_; }

private:
  // An integer that T holds: a value that would wrap (4294967297 read as 1) is refused.
  template <class T>
  T checked_integer(const toml::node* n, const std::string& key, const char* expected) const {
    const std::int64_t v = *n->value<std::int64_t>();
    if constexpr (sizeof(T) < sizeof(std::int64_t))
      if (v < std::int64_t(std::numeric_limits<T>::min()) ||
          v > std::int64_t(std::numeric_limits<T>::max()))
        fail(n, key, fmt::format("expected {} (got {}, out of range)", expected, v));
    return static_cast<T>(v);
  }

  std::string file_;
  const toml::table& table_;
  std::string section_;
  RaiseError raise_;
  std::set<std::string> seen_;
};

} // namespace sortlast::sim
