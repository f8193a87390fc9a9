#include "base/scene_node.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pulvis {

namespace {
std::string fmt_number(double v) {
  return fmt::format("{:g}", v);
}

/// The text of a node as the user wrote it (for messages).
std::string shown(const YAML::Node& n) {
  if (!n)
    return "<missing>";
  if (n.IsScalar())
    return n.Scalar();
  if (n.IsNull())
    return "<empty>";
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}
} // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v))
    return false;
  if (min_open ? !(v > min) : !(v >= min))
    return false;
  if (max_open ? !(v < max) : !(v <= max))
    return false;
  return true;
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    return fmt::format("a number in {}{}, {}{}", min_open ? "(" : "[", fmt_number(min),
                       fmt_number(max), max_open ? ")" : "]");
  if (lo)
    return fmt::format("a number {} {}", min_open ? ">" : ">=", fmt_number(min));
  if (hi)
    return fmt::format("a number {} {}", max_open ? "<" : "<=", fmt_number(max));
  return "a finite number";
}

std::string did_you_mean(const std::string& word, const std::set<std::string>& known) {
  std::string best;
  size_t      best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& k : known) {
    std::vector<size_t> prev(k.size() + 1), cur(k.size() + 1);
    for (size_t j = 0; j <= k.size(); ++j)
      prev[j] = j;
    for (size_t i = 1; i <= word.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= k.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (word[i - 1] != k[j - 1])});
      std::swap(prev, cur);
    }
    if (prev[k.size()] < best_d) {
      best_d = prev[k.size()];
      best   = k;
    }
  }
  return best;
}

SceneNode::SceneNode(const YAML::Node& node, std::shared_ptr<Context> ctx, std::string path)
    : node_(node), ctx_(std::move(ctx)), path_(std::move(path)) {}

SceneNode SceneNode::load_file(const std::string& path) {
  auto ctx  = std::make_shared<Context>();
  ctx->file = path;
  ctx->dir  = std::filesystem::path(path).parent_path().string();
  std::ifstream in(path);
  if (!in)
    throw InputError(fmt::format("{}: cannot open the scene file", path));
  try {
    return SceneNode(YAML::Load(in), ctx, "");
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: {}", path, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
}

SceneNode SceneNode::load_string(const std::string& text, const std::string& name) {
  auto ctx  = std::make_shared<Context>();
  ctx->file = name;
  try {
    return SceneNode(YAML::Load(text), ctx, "");
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: {}", name, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
}

void SceneNode::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected key.path=value", assignment));
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  YAML::Node        parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("--set {}: value '{}' is not valid YAML: {}", key, value, e.msg));
  }
  std::vector<std::string> parts;
  std::stringstream        ss(key);
  for (std::string p; std::getline(ss, p, '.');)
    parts.push_back(p);
  // Walk with yaml-cpp's reference semantics; create maps along the way for new keys.
  std::vector<YAML::Node> chain{node_};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    YAML::Node next;
    if (cur.IsSequence()) {
      size_t idx = 0;
      try {
        idx = std::stoul(parts[i]);
      } catch (...) {
        throw InputError(fmt::format("--set {}: '{}' must be a list index", key, parts[i]));
      }
      if (idx >= cur.size())
        throw InputError(fmt::format("--set {}: index {} is past the end of a list of {}", key, idx,
                                     cur.size()));
      next = cur[idx];
    } else {
      next = cur[parts[i]];
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  if (parent.IsSequence()) {
    size_t idx = std::stoul(parts.back());
    if (idx >= parent.size())
      throw InputError(fmt::format("--set {}: index {} is past the end", key, idx));
    parent[idx] = parsed;
  } else {
    parent[parts.back()] = parsed;
  }
  ctx_->overridden.insert(key);
}

std::string SceneNode::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string SceneNode::where_of(const YAML::Node& n) const {
  if (n && n.Mark().line >= 0)
    return fmt::format("{}:{}:{}", ctx_->file, n.Mark().line + 1, n.Mark().column + 1);
  return ctx_->file;
}

std::string SceneNode::where() const {
  return where_of(node_);
}

void SceneNode::fail(const std::string& key, const std::string& what) const {
  const YAML::Node  n   = raw(key);
  const std::string kp  = key.empty() ? path_ : key_path(key);
  const std::string src = ctx_->overridden.count(kp) ? " (set on the command line)" : "";
  if (n && !key.empty())
    throw InputError(fmt::format("{}: {} = {}{}: {}", where_of(n), kp, shown(n), src, what));
  if (key.empty())
    throw InputError(fmt::format("{}: {} = {}: {}", where_of(node_), kp.empty() ? "<scene>" : kp,
                                 shown(node_), what));
  throw InputError(fmt::format("{}: {}: {}", where_of(node_), kp, what));
}

YAML::Node SceneNode::raw(const std::string& key) const {
  if (key.empty())
    return node_;
  if (!node_.IsMap())
    return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& c = node_;
  return c[key];
}

void SceneNode::mark_asked(const std::string& key) const {
  ctx_->asked[path_].insert(key);
}

bool SceneNode::has(const std::string& key) const {
  mark_asked(key);
  const YAML::Node n = raw(key);
  return n.IsDefined() && !n.IsNull();
}

SceneNode SceneNode::child(const std::string& key) const {
  mark_asked(key);
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull())
    fail(key, "this section is required");
  if (!n.IsMap() && !n.IsSequence())
    fail(key, "expected a section (a map or a list)");
  return SceneNode(n, ctx_, key_path(key));
}

std::optional<SceneNode> SceneNode::optional_child(const std::string& key) const {
  if (!has(key))
    return std::nullopt;
  return child(key);
}

std::vector<SceneNode> SceneNode::list(const std::string& key) const {
  mark_asked(key);
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull())
    fail(key, "a list is required here");
  if (!n.IsSequence())
    fail(key, "expected a list");
  return SceneNode(n, ctx_, key_path(key)).items();
}

std::vector<SceneNode> SceneNode::items() const {
  if (!node_.IsSequence())
    fail("", "expected a list");
  std::vector<SceneNode> out;
  for (size_t i = 0; i < node_.size(); ++i)
    out.push_back(SceneNode(node_[i], ctx_, fmt::format("{}[{}]", path_, i)));
  return out;
}

std::vector<std::string> SceneNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap())
    return out;
  for (const auto& kv : node_)
    out.push_back(kv.first.as<std::string>());
  return out;
}

SceneNode SceneNode::entry(const std::string& key) const {
  mark_asked(key);
  return SceneNode(raw(key), ctx_, key_path(key));
}

template <class T> T SceneNode::scalar_as(const std::string& key, const char* type) const {
  const YAML::Node n = raw(key);
  if (!n.IsScalar())
    fail(key, fmt::format("expected {}", type));
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, fmt::format("expected {}", type));
  }
}

double SceneNode::number(const std::string& key, Range r) const {
  mark_asked(key);
  if (!raw(key).IsDefined() || raw(key).IsNull())
    fail(key, fmt::format("required: {}", r.describe()));
  const double v = scalar_as<double>(key, "a number");
  if (!r.contains(v))
    fail(key, fmt::format("must be {}", r.describe()));
  return v;
}

double SceneNode::number(const std::string& key, double fallback, Range r) const {
  return has(key) ? number(key, r) : fallback;
}

long SceneNode::integer(const std::string& key, long min, long max) const {
  mark_asked(key);
  if (!raw(key).IsDefined() || raw(key).IsNull())
    fail(key, fmt::format("required: an integer in [{}, {}]", min, max));
  const long v = scalar_as<long>(key, "an integer");
  if (v < min || v > max)
    fail(key, fmt::format("must be an integer in [{}, {}]", min, max));
  return v;
}

long SceneNode::integer(const std::string& key, long fallback, long min, long max) const {
  return has(key) ? integer(key, min, max) : fallback;
}

bool SceneNode::boolean(const std::string& key, bool fallback) const {
  if (!has(key))
    return fallback;
  return scalar_as<bool>(key, "true or false");
}

std::string SceneNode::text(const std::string& key) const {
  mark_asked(key);
  if (!raw(key).IsDefined() || raw(key).IsNull())
    fail(key, "required: a string");
  return scalar_as<std::string>(key, "a string");
}

std::string SceneNode::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string SceneNode::choice(const std::string& key, const std::vector<std::string>& allowed,
                              std::optional<std::string> fallback) const {
  std::string list;
  for (const auto& a : allowed)
    list += (list.empty() ? "" : ", ") + a;
  if (!has(key)) {
    if (fallback)
      return *fallback;
    fail(key, fmt::format("required: one of {}", list));
  }
  std::string v = text(key);
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end())
    return v;
  const std::string guess = did_you_mean(v, std::set<std::string>(allowed.begin(), allowed.end()));
  fail(key, fmt::format("must be one of {}{}", list,
                        guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess)));
}

std::vector<double> SceneNode::numbers(const std::string& key) const {
  mark_asked(key);
  const YAML::Node n = raw(key);
  if (!n.IsSequence())
    fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    try {
      out.push_back(n[i].as<double>());
    } catch (const YAML::Exception&) {
      fail(key, fmt::format("item {} is not a number", i));
    }
    if (!std::isfinite(out.back()))
      fail(key, fmt::format("item {} is not finite", i));
  }
  return out;
}

Vec3 SceneNode::vector(const std::string& key) const {
  const auto v = numbers(key);
  if (v.size() != 3)
    fail(key, "expected a list of 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}

Vec3 SceneNode::vector(const std::string& key, const Vec3& fallback) const {
  return has(key) ? vector(key) : fallback;
}

std::string SceneNode::file_path(const std::string& key) const {
  const std::string     name = text(key);
  std::filesystem::path p(name);
  if (p.is_relative() && !ctx_->dir.empty())
    p = std::filesystem::path(ctx_->dir) / p;
  if (!std::filesystem::exists(p))
    fail(key, fmt::format("file not found: {}", p.string()));
  return p.string();
}

double SceneNode::as_number(Range r) const {
  double v = 0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("", "expected a number");
  }
  if (!r.contains(v))
    fail("", fmt::format("must be {}", r.describe()));
  return v;
}

std::string SceneNode::as_text() const {
  if (!node_.IsScalar())
    fail("", "expected a string");
  return node_.as<std::string>();
}

bool SceneNode::overridden(const std::string& key) const {
  return ctx_->overridden.count(key_path(key)) > 0;
}

std::string SceneNode::as_yaml() const {
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << node_;
  return out.c_str();
}

void SceneNode::finish() const {
  if (!node_.IsMap())
    return;
  const auto& asked = ctx_->asked[path_];
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (asked.count(k))
      continue;
    const std::string guess = did_you_mean(k, asked);
    std::string       known;
    for (const auto& a : asked)
      known += (known.empty() ? "" : ", ") + a;
    throw InputError(fmt::format("{}: unknown key '{}'{}{}", where_of(kv.first), key_path(k),
                                 guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess),
                                 known.empty() ? "" : fmt::format("; allowed here: {}", known)));
  }
}

} // namespace pulvis
