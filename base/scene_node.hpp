#pragma once
/// @file scene_node.hpp
/// @brief Validated access to a YAML scene (yaml-cpp), the one user-facing input format.
///
/// Every read names its key; a wrong type, a value out of range or a missing required key throws
/// InputError with "file:line:column: key.path = value: what is allowed". After a section has been
/// read, finish() rejects every key that was never asked for, with a "did you mean" suggestion.
/// Readers therefore ask for every key they know, optional ones included, before finish().

#include "base/error.hpp"
#include "base/vec3.hpp"

#include <yaml-cpp/yaml.h>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace pulvis {

/// Allowed interval of a number; open or closed at each end.
struct Range {
  double min      = -std::numeric_limits<double>::infinity();
  double max      = std::numeric_limits<double>::infinity();
  bool   min_open = false;
  bool   max_open = false;

  [[nodiscard]] bool        contains(double v) const;
  [[nodiscard]] std::string describe() const;

  static constexpr Range positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  static constexpr Range non_negative() { return {0.0}; }
  static constexpr Range unit_open() { return {0.0, 1.0, true, true}; } ///< (0, 1)
  static constexpr Range unit_closed() { return {0.0, 1.0}; }           ///< [0, 1]
  static constexpr Range at_least(double v) { return {v}; }
};

/// The most YAML nodes a scene may hold once its aliases are expanded (refused when read, with
/// exit 2): a real scene has hundreds; a few kilobytes of nested aliases can expand to billions.
inline constexpr std::size_t kMaxSceneNodes = 1000000;

/// A node of a scene file, with its dotted path and the file it came from.
class SceneNode {
public:
  /// Parses a file; throws InputError if it cannot be read or is not valid YAML.
  static SceneNode load_file(const std::string& path);
  /// Parses a string (tests, --set values); `name` stands for the file in messages.
  static SceneNode load_string(const std::string& text, const std::string& name = "<string>");

  /// Applies an override "a.b.0.c=value" (value parsed as YAML) before reading.
  void apply_override(const std::string& assignment);

  [[nodiscard]] bool                     has(const std::string& key) const;
  [[nodiscard]] SceneNode                child(const std::string& key) const; ///< required map/list
  [[nodiscard]] std::optional<SceneNode> optional_child(const std::string& key) const;
  [[nodiscard]] std::vector<SceneNode>   list(const std::string& key) const; ///< required list
  [[nodiscard]] std::vector<SceneNode>   items() const;                      ///< this node as list
  /// Keys of this map in file order (for maps whose keys are user names, e.g. materials).
  [[nodiscard]] std::vector<std::string> keys() const;
  [[nodiscard]] SceneNode entry(const std::string& key) const; ///< value of a user key

  [[nodiscard]] double number(const std::string& key, Range r = {}) const;
  [[nodiscard]] double number(const std::string& key, double fallback, Range r = {}) const;
  [[nodiscard]] long   integer(const std::string& key, long min, long max) const;
  [[nodiscard]] long   integer(const std::string& key, long fallback, long min, long max) const;
  [[nodiscard]] bool   boolean(const std::string& key, bool fallback) const;
  [[nodiscard]] std::string text(const std::string& key) const;
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `allowed`.
  [[nodiscard]] std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                                   std::optional<std::string> fallback = std::nullopt) const;
  [[nodiscard]] Vec3        vector(const std::string& key) const;
  [[nodiscard]] Vec3        vector(const std::string& key, const Vec3& fallback) const;
  [[nodiscard]] std::vector<double> numbers(const std::string& key) const;
  /// A file path, resolved relative to the scene file's directory; must exist.
  [[nodiscard]] std::string file_path(const std::string& key) const;

  /// This node itself as a number / string (for list items).
  [[nodiscard]] double      as_number(Range r = {}) const;
  [[nodiscard]] std::string as_text() const;
  /// This node as one line of YAML in flow style (for passing it on as a `--set` value).
  [[nodiscard]] std::string as_yaml() const;

  /// Every scalar under this node as (dotted path, text), in file order; lists by index, an
  /// empty map or list as "{}" or "[]", null as "~" (what a restart compares, run_checkpoint.cpp).
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> flatten() const;

  /// True if `key` of this node was set by apply_override (on the command line).
  [[nodiscard]] bool overridden(const std::string& key) const;

  /// Rejects keys of this map that no reader asked for.
  void finish() const;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file() const { return ctx_->file; }
  [[nodiscard]] std::string        where() const; ///< "file:line:col"
  [[nodiscard]] bool               is_map() const { return node_.IsMap(); }
  [[nodiscard]] bool               is_list() const { return node_.IsSequence(); }
  [[nodiscard]] bool               is_scalar() const { return node_.IsScalar(); }
  [[nodiscard]] bool               is_null() const { return !node_ || node_.IsNull(); }

  /// Throws InputError pointing at `key` of this node.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

private:
  struct Context {
    std::string file;
    std::string dir;
    // Keys asked for, per map node (identified by its path).
    std::map<std::string, std::set<std::string>> asked;
    std::set<std::string>                        overridden;
  };
  SceneNode(const YAML::Node& node, std::shared_ptr<Context> ctx, std::string path);
  [[nodiscard]] YAML::Node           raw(const std::string& key) const;
  [[nodiscard]] std::string          key_path(const std::string& key) const;
  [[nodiscard]] std::string          where_of(const YAML::Node& n) const;
  [[nodiscard]] std::string          origin(const std::string& path) const;
  void                               mark_asked(const std::string& key) const;
  template <class T> [[nodiscard]] T scalar_as(const std::string& key, const char* type) const;

  YAML::Node               node_;
  std::shared_ptr<Context> ctx_;
  std::string              path_;
};

/// Levenshtein-closest candidate within a small edit distance, or empty.
[[nodiscard]] std::string did_you_mean(const std::string& word, const std::set<std::string>& known);

} // namespace pulvis
