#include "base/scene_node.hpp"

#include <yaml-cpp/depthguard.h>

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

/// Throws InputError for a key that appears twice in one map: yaml-cpp keeps both and answers
/// lookups with the first, so a second `density: -5` (or a second material of the same name)
/// would be ignored without a word.
/// It also counts the nodes it visits, aliases expanded (`*name` repeats the anchored node): a
/// few kilobytes of nested aliases expand to billions of nodes that every later walk of the
/// scene would visit, so a scene beyond kMaxSceneNodes is refused here, where the walk is cheap.
void refuse_duplicate_keys(const YAML::Node& n, const std::string& file, const std::string& path,
                           std::size_t& visited) {
  if (++visited > kMaxSceneNodes) {
    const auto& mark = n.Mark();
    throw InputError(fmt::format(
        "{}:{}:{}: {}: the scene expands to more than {} YAML nodes (aliases `*name` repeat what "
        "they name): a scene file is at most that large once its aliases are written out",
        file, mark.line + 1, mark.column + 1, path.empty() ? "<scene>" : path, kMaxSceneNodes));
  }
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      refuse_duplicate_keys(n[i], file, fmt::format("{}[{}]", path, i), visited);
    return;
  }
  if (!n.IsMap())
    return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : n) {
    const auto& mark = kv.first.Mark();
    if (!kv.first.IsScalar())
      throw InputError(fmt::format("{}:{}:{}: {}: a key must be a plain name, not {}", file,
                                   mark.line + 1, mark.column + 1, path.empty() ? "<scene>" : path,
                                   shown(kv.first)));
    const std::string key  = kv.first.Scalar();
    const std::string full = path.empty() ? key : path + "." + key;
    const auto [it, fresh] = seen.emplace(key, mark);
    if (!fresh)
      throw InputError(fmt::format("{}:{}:{}: key '{}' appears twice in this map (first at line "
                                   "{}); each key may be given once",
                                   file, mark.line + 1, mark.column + 1, full,
                                   it->second.line + 1));
    refuse_duplicate_keys(kv.second, file, full, visited);
  }
}

void refuse_duplicate_keys(const YAML::Node& n, const std::string& file, const std::string& path) {
  std::size_t visited = 0;
  refuse_duplicate_keys(n, file, path, visited);
}

/// The one YAML document of a scene; a second document (after `---`) is refused, not ignored.
YAML::Node parse_document(std::istream& in, const std::string& file) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(in);
  } catch (const YAML::DeepRecursion& e) { // yaml-cpp says only "bad file"
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: nested more than {} levels deep (the "
                                 "parser's limit; a scene needs a handful)",
                                 file, e.mark.line + 1, e.mark.column + 1, e.depth()));
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: {}", file, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
  if (docs.size() > 1 && !docs[1].IsNull()) {
    const auto& mark = docs[1].Mark();
    throw InputError(fmt::format("{}:{}: a second YAML document begins here; a scene file holds "
                                 "one document (remove the `---` and what follows, or merge it)",
                                 file, mark.line >= 0 ? mark.line + 1 : 0));
  }
  YAML::Node doc = docs.empty() ? YAML::Node() : docs.front();
  refuse_duplicate_keys(doc, file, "");
  return doc;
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
  return SceneNode(parse_document(in, path), ctx, "");
}

SceneNode SceneNode::load_string(const std::string& text, const std::string& name) {
  auto ctx  = std::make_shared<Context>();
  ctx->file = name;
  std::istringstream in(text);
  return SceneNode(parse_document(in, name), ctx, "");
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
  refuse_duplicate_keys(parsed, "--set " + key, key);
  std::vector<std::string> parts;
  std::stringstream        ss(key);
  for (std::string p; std::getline(ss, p, '.');)
    parts.push_back(p);
  if (key.back() == '.')
    parts.emplace_back();
  for (const auto& p : parts)
    if (p.empty())
      throw InputError(fmt::format("--set {}: a key path is names joined by single dots", key));
  // Walk with yaml-cpp's reference semantics; maps are created along the way for new keys, a
  // list is entered by index, and a plain value cannot be entered at all.
  auto prefix = [&](std::size_t n) {
    std::string out;
    for (std::size_t k = 0; k < n; ++k)
      out += (k ? "." : "") + parts[k];
    return out;
  };
  auto index_of = [&](const YAML::Node& list, std::size_t i) {
    const std::string& part = parts[i];
    if (part.find_first_not_of("0123456789") != std::string::npos || part.size() > 9)
      throw InputError(fmt::format("--set {}: '{}' is a list, so '{}' must be an index ({})", key,
                                   prefix(i), part,
                                   list.size() == 0 ? std::string("the list is empty")
                                                    : fmt::format("0 to {}", list.size() - 1)));
    const std::size_t idx = std::stoul(part);
    if (idx >= list.size())
      throw InputError(fmt::format("--set {}: index {} is past the end of '{}', a list of {}", key,
                                   idx, prefix(i), list.size()));
    return idx;
  };
  YAML::Node cur = node_;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (cur.IsDefined() && !cur.IsNull() && cur.IsScalar())
      throw InputError(fmt::format("--set {}: '{}' is a value ({}), not a section with keys", key,
                                   i == 0 ? std::string("<scene>") : prefix(i), shown(cur)));
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      const std::size_t idx = index_of(cur, i);
      if (last)
        cur[idx] = parsed;
      else
        cur.reset(cur[idx]);
    } else if (last) {
      cur[parts[i]] = parsed;
    } else {
      cur.reset(cur[parts[i]]);
    }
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

std::string SceneNode::origin(const std::string& path) const {
  // The key itself or a section above it may have come from --set (its marks are those of the
  // --set value, not of the file).
  for (const auto& key : ctx_->overridden) {
    // "particles.0.count" names the path "particles[0].count".
    std::string o;
    for (std::size_t start = 0; start <= key.size();) {
      const std::size_t dot  = std::min(key.find('.', start), key.size());
      const std::string part = key.substr(start, dot - start);
      const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
      o += index ? "[" + part + "]" : (o.empty() ? "" : ".") + part;
      start = dot + 1;
    }
    if (path == o || (path.size() > o.size() && path.compare(0, o.size(), o) == 0 &&
                      (path[o.size()] == '.' || path[o.size()] == '[')))
      return fmt::format(" (set on the command line: --set {}=...)", key);
  }
  return "";
}

void SceneNode::fail(const std::string& key, const std::string& what) const {
  const YAML::Node  n   = raw(key);
  const std::string kp  = key.empty() ? path_ : key_path(key);
  const std::string src = origin(kp);
  // A value from --set has no place in the file: name the file alone.
  if (n && !key.empty())
    throw InputError(fmt::format("{}: {} = {}{}: {}", src.empty() ? where_of(n) : ctx_->file, kp,
                                 shown(n), src, what));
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
  const YAML::Node  n = c[key];
  // A missing key of a const map is an invalid ("zombie") node that throws on every question;
  // an undefined node answers "not there".
  return n.IsDefined() ? n : YAML::Node(YAML::NodeType::Undefined);
}

void SceneNode::mark_asked(const std::string& key) const {
  // A reader asks for keys of a section: a list or a value written where the section belongs
  // (`contact: [1, 2]`) must not read as "no keys given, take the defaults".
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    throw InputError(fmt::format(
        "{}: {} = {}{}: expected a map of keys (such as '{}: ...'), not {}",
        origin(path_).empty() ? where_of(node_) : ctx_->file, path_.empty() ? "<scene>" : path_,
        shown(node_), origin(path_), key, node_.IsSequence() ? "a list" : "a single value"));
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
  if (!n.IsDefined() || n.IsNull())
    fail(key, "required: a list of numbers");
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

namespace {
void flatten_into(const YAML::Node& n, const std::string& path,
                  std::vector<std::pair<std::string, std::string>>& out) {
  const auto join = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  if (n.IsMap()) {
    if (n.size() == 0)
      out.emplace_back(path, "{}");
    for (const auto& kv : n)
      flatten_into(kv.second, join(kv.first.Scalar()), out);
  } else if (n.IsSequence()) {
    if (n.size() == 0)
      out.emplace_back(path, "[]");
    for (std::size_t i = 0; i < n.size(); ++i)
      flatten_into(n[i], join(std::to_string(i)), out);
  } else {
    out.emplace_back(path, n.IsScalar() ? n.Scalar() : std::string("~"));
  }
}
} // namespace

std::vector<std::pair<std::string, std::string>> SceneNode::flatten() const {
  std::vector<std::pair<std::string, std::string>> out;
  flatten_into(node_, path_, out);
  return out;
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
    const std::string full = key_path(k);
    for (const auto& o : ctx_->overridden)
      if (o == full || o.starts_with(full + "."))
        throw InputError(
            fmt::format("{}: --set {}=...: unknown key '{}'{}{}", ctx_->file, o, full,
                        guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess),
                        known.empty() ? "" : fmt::format("; allowed here: {}", known)));
    throw InputError(fmt::format("{}: unknown key '{}'{}{}", where_of(kv.first), key_path(k),
                                 guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess),
                                 known.empty() ? "" : fmt::format("; allowed here: {}", known)));
  }
}

} // namespace pulvis
