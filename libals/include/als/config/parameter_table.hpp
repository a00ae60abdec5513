#pragma once
// A table of named parameters over a program's settings struct: the one
// place that says which TOML section and key sets which field, its unit and
// what it means. TOML files, --set overrides and the JSON dump all go through
// it, so they cannot disagree. als-study, als-tracker and als-sim each build
// theirs from the shared libals entries plus their own.
//
// Rules: an unknown section or key is an error; a value of the wrong type is
// an error; both name the key. Ranges are checked by the blocks' own
// Params::validate(), which the program calls after loading (see config.hpp).

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace als {

//! A configuration mistake, with the file or flag and the key in the message.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ValueRef = std::variant<double*, bool*, std::uint64_t*, std::int64_t*, std::string*>;

struct ParameterEntry {
  std::string section;      //!< TOML table, e.g. "controller"
  std::string key;          //!< key in it, e.g. "kd_s"
  std::string unit;         //!< SI unit, "-" when dimensionless
  std::string description;  //!< one line
  std::function<ValueRef(void*)> ref;  //!< the field in a root struct
  //! A running program applies a new value on reload (SIGHUP); otherwise it takes a restart.
  bool applied_on_reload{false};
  std::string name() const { return section + "." + key; }
};

//! Type-erased core: operates on a root struct behind void*.
class ParameterTableBase {
 public:
  //! Applies a TOML document; source names it in errors. Returns the keys set.
  std::set<std::string> apply_toml(void* root, std::string_view text, std::string_view source) const;
  //! Applies one "section.key=value" assignment; returns the key set.
  std::string apply_assignment(void* root, std::string_view assignment) const;
  //! {section: {key: {"value": v, "unit": u, "description": d}}}
  nlohmann::json to_json(void* root) const;
  //! A commented TOML document with every key at its current value.
  std::string to_toml(void* root) const;
  const std::vector<ParameterEntry>& entries() const noexcept { return entries_; }
  //! The entries whose values differ between two roots, in table order.
  std::vector<const ParameterEntry*> differences(void* a, void* b) const;

 protected:
  const ParameterEntry* find(std::string_view section, std::string_view key) const;
  //! Sets applied_on_reload of each entry named ("section.key") or in a named
  //! section ("section"); a name that matches nothing is a programming error.
  void mark_reload(std::initializer_list<std::string_view> names, bool applied);
  std::vector<ParameterEntry> entries_;
};

template <class Root>
class ParameterTable : public ParameterTableBase {
 public:
  using Accessor = std::function<ValueRef(Root&)>;

  ParameterTable& add(std::string section, std::string key, std::string unit, std::string description,
                      Accessor accessor) {
    entries_.push_back(ParameterEntry{std::move(section), std::move(key), std::move(unit), std::move(description),
                                      [a = std::move(accessor)](void* r) { return a(*static_cast<Root*>(r)); }});
    return *this;
  }

  //! Adds every entry of another table, reached through a member of Root.
  template <class Sub>
  ParameterTable& add_all(const ParameterTable<Sub>& sub, std::function<Sub&(Root&)> member) {
    for (const auto& e : sub.entries()) {
      ParameterEntry copy = e;
      copy.ref = [inner = e.ref, member](void* r) { return inner(&member(*static_cast<Root*>(r))); };
      entries_.push_back(std::move(copy));
    }
    return *this;
  }

  std::set<std::string> apply_toml(Root& root, std::string_view text, std::string_view source) const {
    return ParameterTableBase::apply_toml(&root, text, source);
  }
  std::string apply_assignment(Root& root, std::string_view assignment) const {
    return ParameterTableBase::apply_assignment(&root, assignment);
  }
  nlohmann::json to_json(const Root& root) const {
    return ParameterTableBase::to_json(const_cast<Root*>(&root));
  }
  std::string to_toml(const Root& root) const { return ParameterTableBase::to_toml(const_cast<Root*>(&root)); }

  //! What a running program applies on reload: sections or section.key names.
  ParameterTable& applied_on_reload(std::initializer_list<std::string_view> names) {
    mark_reload(names, true);
    return *this;
  }
  //! Exceptions to applied_on_reload: these keys take a restart.
  ParameterTable& takes_restart(std::initializer_list<std::string_view> names) {
    mark_reload(names, false);
    return *this;
  }
  //! The keys whose new value a reload from running to fresh cannot apply.
  std::vector<std::string> restart_keys(const Root& running, const Root& fresh) const {
    std::vector<std::string> keys;
    for (const auto* e : differences(const_cast<Root*>(&running), const_cast<Root*>(&fresh)))
      if (!e->applied_on_reload) keys.push_back(e->name());
    return keys;
  }
};

//! Reads a whole file; throws ConfigError naming it when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace als
