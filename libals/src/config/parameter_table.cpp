#include "als/config/parameter_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace als {
namespace {

std::string join_keys(const std::vector<ParameterEntry>& entries, std::string_view section) {
  std::string out;
  for (const auto& e : entries)
    if (e.section == section) out += (out.empty() ? "" : ", ") + e.key;
  return out;
}

std::string join_sections(const std::vector<ParameterEntry>& entries) {
  std::set<std::string> sections;
  std::string out;
  for (const auto& e : entries)
    if (sections.insert(e.section).second) out += (out.empty() ? "" : ", ") + e.section;
  return out;
}

const char* type_name(const ValueRef& ref) {
  if (std::holds_alternative<double*>(ref)) return "a number";
  if (std::holds_alternative<bool*>(ref)) return "true or false";
  if (std::holds_alternative<std::uint64_t*>(ref)) return "a non-negative integer";
  if (std::holds_alternative<std::int64_t*>(ref)) return "an integer";
  return "a string";
}

std::string describe(const toml::node& node) {
  std::ostringstream os;
  switch (node.type()) {
    case toml::node_type::string: os << "the string \"" << *node.value<std::string>() << "\""; break;
    case toml::node_type::table: os << "a table"; break;
    case toml::node_type::array: os << "an array"; break;
    default: node.visit([&](auto&& v) { os << v; }); break;
  }
  return os.str();
}

std::string where(const toml::node& node, std::string_view source) {
  const auto& src = node.source();
  std::ostringstream os;
  os << source;
  if (src.begin.line) os << ":" << src.begin.line;
  return os.str();
}

// Sets the field from a TOML node; returns false when the type does not fit.
bool assign(const ValueRef& ref, const toml::node& node) {
  return std::visit(
      [&](auto* field) -> bool {
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, double>) {
          if (auto v = node.value_exact<double>()) { *field = *v; return true; }
          if (auto i = node.value_exact<std::int64_t>()) { *field = static_cast<double>(*i); return true; }
          return false;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (auto v = node.value_exact<bool>()) { *field = *v; return true; }
          return false;
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          if (auto i = node.value_exact<std::int64_t>(); i && *i >= 0) {
            *field = static_cast<std::uint64_t>(*i);
            return true;
          }
          return false;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          if (auto i = node.value_exact<std::int64_t>()) { *field = *i; return true; }
          return false;
        } else {
          if (auto v = node.value_exact<std::string>()) { *field = *v; return true; }
          return false;
        }
      },
      ref);
}

// Sets the field from command-line text; returns false when it does not parse.
bool assign_text(const ValueRef& ref, std::string_view text) {
  return std::visit(
      [&](auto* field) -> bool {
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, double>) {
          double v = 0.0;
          auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
          if (ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(v)) return false;
          *field = v;
          return true;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (text == "true" || text == "on" || text == "1") { *field = true; return true; }
          if (text == "false" || text == "off" || text == "0") { *field = false; return true; }
          return false;
        } else if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int64_t>) {
          T v = 0;
          auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
          if (ec != std::errc{} || ptr != text.data() + text.size()) return false;
          *field = v;
          return true;
        } else {
          *field = std::string(text);
          return true;
        }
      },
      ref);
}

}  // namespace

const ParameterEntry* ParameterTableBase::find(std::string_view section, std::string_view key) const {
  for (const auto& e : entries_)
    if (e.section == section && e.key == key) return &e;
  return nullptr;
}

std::vector<const ParameterEntry*> ParameterTableBase::differences(void* a, void* b) const {
  std::vector<const ParameterEntry*> out;
  for (const auto& e : entries_) {
    const ValueRef ra = e.ref(a), rb = e.ref(b);
    const bool same = std::visit(
        [&](auto* x) {
          using Field = std::remove_pointer_t<decltype(x)>;
          const Field& y = *std::get<Field*>(rb);
          if constexpr (std::is_floating_point_v<Field>)
            return *x == y || (std::isnan(*x) && std::isnan(y));
          else
            return *x == y;
        },
        ra);
    if (!same) out.push_back(&e);
  }
  return out;
}

void ParameterTableBase::mark_reload(std::initializer_list<std::string_view> names, bool applied) {
  for (const auto name : names) {
    bool matched = false;
    for (auto& e : entries_)
      if (e.section == name || e.name() == name) {
        e.applied_on_reload = applied;
        matched = true;
      }
    if (!matched) throw std::logic_error("parameter table: no section or key '" + std::string(name) + "' to mark");
  }
}

std::set<std::string> ParameterTableBase::apply_toml(void* root, std::string_view text,
                                                     std::string_view source) const {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw ConfigError(os.str());
  }
  std::set<std::string> set_keys;
  for (const auto& [section_key, section_node] : doc) {
    const std::string section(section_key.str());
    const auto* table = section_node.as_table();
    if (!table) {
      throw ConfigError(where(section_node, source) + ": '" + section +
                        "' must be a table such as [" + section + "]; known tables: " + join_sections(entries_));
    }
    if (join_keys(entries_, section).empty())
      throw ConfigError(where(section_node, source) + ": unknown table [" + section +
                        "]; known tables: " + join_sections(entries_));
    for (const auto& [key_name, value] : *table) {
      const std::string key(key_name.str());
      const ParameterEntry* entry = find(section, key);
      if (!entry)
        throw ConfigError(where(value, source) + ": unknown key '" + section + "." + key + "'; keys in [" +
                          section + "]: " + join_keys(entries_, section));
      const ValueRef ref = entry->ref(root);
      if (!assign(ref, value))
        throw ConfigError(where(value, source) + ": " + entry->name() + " = " + describe(value) + ": expected " +
                          type_name(ref) + (entry->unit != "-" ? " [" + entry->unit + "]" : ""));
      set_keys.insert(entry->name());
    }
  }
  return set_keys;
}

std::string ParameterTableBase::apply_assignment(void* root, std::string_view assignment) const {
  const auto eq = assignment.find('=');
  const auto dot = assignment.substr(0, eq).find('.');
  if (eq == std::string_view::npos || dot == std::string_view::npos)
    throw ConfigError("--set '" + std::string(assignment) + "': expected section.key=value, e.g. controller.kd_s=2");
  const auto section = assignment.substr(0, dot);
  const auto key = assignment.substr(dot + 1, eq - dot - 1);
  const auto text = assignment.substr(eq + 1);
  if (join_keys(entries_, section).empty())
    throw ConfigError("--set '" + std::string(assignment) + "': unknown table '" + std::string(section) +
                      "'; known tables: " + join_sections(entries_));
  const ParameterEntry* entry = find(section, key);
  if (!entry)
    throw ConfigError("--set '" + std::string(assignment) + "': unknown key '" + std::string(section) + "." +
                      std::string(key) + "'; keys in [" + std::string(section) + "]: " + join_keys(entries_, section));
  const ValueRef ref = entry->ref(root);
  if (!assign_text(ref, text))
    throw ConfigError("--set " + entry->name() + "='" + std::string(text) + "': expected " + type_name(ref) +
                      (entry->unit != "-" ? " [" + entry->unit + "]" : ""));
  return entry->name();
}

nlohmann::json ParameterTableBase::to_json(void* root) const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& e : entries_) {
    nlohmann::json value;
    std::visit([&](auto* field) { value = *field; }, e.ref(root));
    out[e.section][e.key] = {{"value", value}, {"unit", e.unit}, {"description", e.description}};
  }
  return out;
}

std::string ParameterTableBase::to_toml(void* root) const {
  std::ostringstream os;
  os.precision(17);
  // One table per section, in the order sections first appear: TOML refuses
  // a table defined twice, and one section's entries may be registered apart.
  std::vector<std::string> sections;
  for (const auto& e : entries_)
    if (std::find(sections.begin(), sections.end(), e.section) == sections.end()) sections.push_back(e.section);
  for (const auto& section : sections) {
    os << (os.tellp() > 0 ? "\n" : "") << "[" << section << "]\n";
    for (const auto& e : entries_) {
      if (e.section != section) continue;
      os << e.key << " = ";
      std::visit(
          [&](auto* field) {
            using T = std::remove_pointer_t<decltype(field)>;
            if constexpr (std::is_same_v<T, bool>) os << (*field ? "true" : "false");
            else if constexpr (std::is_same_v<T, std::string>) os << toml::value<std::string>(*field);
            else if constexpr (std::is_same_v<T, double>) {
              // Shortest form that reads back to the same double, always with a
              // decimal point or exponent so TOML reads it as a float.
              char buf[64];
              std::string s(buf, std::to_chars(buf, buf + sizeof buf, *field).ptr);
              if (s.find_first_of(".eE") == std::string::npos && s.find("inf") == std::string::npos) s += ".0";
              os << s;
            } else os << *field;
          },
          e.ref(root));
      os << "  # [" << e.unit << "] " << e.description << "\n";
    }
  }
  return os.str();
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError("config file '" + path + "' does not exist");
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError("config file '" + path + "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read config file '" + path + "'");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw ConfigError("error while reading config file '" + path + "'");
  return os.str();
}

}  // namespace als
