// Parse a scene file, merge --set overrides, and check every key against the
// schema: unknown keys, wrong types, missing required keys, out-of-range
// values. Produces the ResolvedScene with every default filled in.

#include "scene_validation.hpp"

#include "did_you_mean.hpp"
#include "solver/errors.hpp"

#include <toml.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace millsim::scene {

namespace {

using Toml = toml::basic_value<toml::discard_comments, std::map, std::vector>;

std::string join(const std::string& prefix, const std::string& name) { return prefix.empty() ? name : prefix + "." + name; }

bool is_plain_name(const std::string& name)
{
  return !name.empty() &&
         std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

std::string parent_of(const std::string& path)
{
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

std::string last_segment(const std::string& path)
{
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// TOML text of a value as the user wrote it, for error messages.
std::string describe_toml(const Toml& v)
{
  if (v.is_floating()) return format_value(v.as_floating());
  if (v.is_integer()) return std::to_string(v.as_integer());
  if (v.is_boolean()) return v.as_boolean() ? "true" : "false";
  if (v.is_string()) return format_value(v.as_string().str);
  if (v.is_array()) {
    std::string text = "[";
    for (const auto& item : v.as_array()) text += (text.size() > 1 ? ", " : "") + describe_toml(item);
    return text + "]";
  }
  if (v.is_table()) return "{table}";
  return "(a date or time)";
}

class Validator {
public:
  Validator(std::string file, std::set<std::string> overridden) : file_(std::move(file)), overridden_(std::move(overridden)) {}

  ResolvedScene run(const Toml& root)
  {
    scene_.file = file_;
    walk(root, "", "");
    complete("", "");
    std::stable_sort(issues_.begin(), issues_.end(), [](const InputIssue& a, const InputIssue& b) {
      // Problems in file order; missing keys (no line) after those with one.
      const int la = a.line > 0 ? a.line : 1 << 30, lb = b.line > 0 ? b.line : 1 << 30;
      return la < lb;
    });
    if (!issues_.empty()) throw InputError(issues_);
    return scene_;
  }

private:
  std::string file_of(const std::string& path) const { return overridden_.count(path) ? "--set" : file_; }
  int line_of(const std::string& path, const Toml& v) const
  {
    return overridden_.count(path) ? 0 : static_cast<int>(v.location().line());
  }

  void report(const std::string& path, const Toml& v, std::string problem)
  {
    issues_.push_back({file_of(path), line_of(path, v), path, describe_toml(v), std::move(problem)});
  }

  // Names allowed directly under a schema section: its keys and sub-sections.
  static std::vector<std::string> children_of(const std::string& schema_section)
  {
    std::vector<std::string> names;
    for (const auto& s : scene_sections())
      if (parent_of(s.path) == schema_section && last_segment(s.path) != "*") names.push_back(last_segment(s.path));
    for (const auto& k : scene_keys())
      if (parent_of(k.path) == schema_section) names.push_back(last_segment(k.path));
    return names;
  }

  void walk(const Toml& table, const std::string& concrete, const std::string& schema)
  {
    const SectionSpec* here = find_section(schema);
    for (const auto& [name, value] : table.as_table()) {
      const std::string path = join(concrete, name);
      const bool named = here && here->named_children;
      const std::string schema_path = join(schema, named ? std::string("*") : name);
      // A dot in a NAME ([materials."a.b"]) would split its dotted key paths.
      if (named && !is_plain_name(name)) {
        report(path, value, "expected a NAME of letters, digits, '_' and '-' (it becomes part of dotted key paths)");
        continue;
      }
      if (const SectionSpec* section = find_section(schema_path)) {
        if (!value.is_table()) {
          // [[materials]] (an array of tables) where [materials.NAME] is meant.
          const std::string form = named ? concrete + ".NAME" : section->named_children ? path + ".NAME" : path;
          report(path, value, "expected a table [" + form + "]");
          continue;
        }
        scene_.sections.insert(path);
        walk(value, path, schema_path);
      } else if (const KeySpec* key = find_key(schema_path)) {
        check_value(*key, path, value);
      } else {
        const auto candidates = children_of(schema);
        const std::string guess = closest_match(name, candidates);
        std::string problem = "unknown key";
        if (!guess.empty())
          problem += "; did you mean " + join(concrete, guess) + "?";
        else {
          std::string list;
          for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + c;
          problem += concrete.empty() ? "; sections are: " + list : "; keys in [" + concrete + "] are: " + list;
        }
        report(path, value, problem);
      }
    }
  }

  void check_value(const KeySpec& key, const std::string& path, const Toml& v)
  {
    written_.insert(path);
    const auto bad = [&] { report(path, v, key.expected()); };
    const auto store = [&](SceneValue value) { scene_.values[path] = {std::move(value), file_of(path), line_of(path, v)}; };
    switch (key.kind) {
      case ValueKind::Real: {
        if (!v.is_floating() && !v.is_integer()) return bad();
        const double x = v.is_floating() ? v.as_floating() : static_cast<double>(v.as_integer());
        // The TOML reader clamps what a double cannot hold (1e400) to its largest.
        if (std::abs(x) == std::numeric_limits<double>::max())
          return report(path, v, "out of the range of a double (at most 1.8e308): " + key.expected());
        if (!std::isfinite(x) || !key.bounds.contains(x)) return bad();
        return store(x);
      }
      case ValueKind::Integer: {
        if (!v.is_integer()) return bad();
        const auto n = static_cast<std::int64_t>(v.as_integer());
        // ... and an integer beyond 64 bits to the limit.
        if (n == std::numeric_limits<std::int64_t>::max() || n == std::numeric_limits<std::int64_t>::min())
          return report(path, v, "out of the range of a 64-bit integer: " + key.expected());
        if (!key.bounds.contains(static_cast<double>(n))) return bad();
        return store(n);
      }
      case ValueKind::Boolean:
        if (!v.is_boolean()) return bad();
        return store(v.as_boolean());
      case ValueKind::String:
        if (!v.is_string()) return bad();
        return store(v.as_string().str);
      case ValueKind::Choice: {
        if (!v.is_string()) return bad();
        const std::string s = v.as_string().str;
        if (std::find(key.choices.begin(), key.choices.end(), s) == key.choices.end()) return bad();
        return store(s);
      }
      case ValueKind::NamePair: {
        if (!v.is_array() || v.as_array().size() != 2 || !v.as_array()[0].is_string() || !v.as_array()[1].is_string()) return bad();
        return store(NamePair{v.as_array()[0].as_string().str, v.as_array()[1].as_string().str});
      }
      case ValueKind::Vector3: {
        if (!v.is_array() || v.as_array().size() != 3) return bad();
        Vector3 x{};
        for (int d = 0; d < 3; ++d) {
          const Toml& c = v.as_array()[d];
          if (!c.is_floating() && !c.is_integer()) return bad();
          x[d] = c.is_floating() ? c.as_floating() : static_cast<double>(c.as_integer());
          if (!std::isfinite(x[d])) return bad();
        }
        return store(x);
      }
    }
  }

  // Required keys and defaults of a present section, then its sub-sections.
  void complete(const std::string& concrete, const std::string& schema)
  {
    for (const auto& key : scene_keys()) {
      if (parent_of(key.path) != schema) continue;
      const std::string path = join(concrete, last_segment(key.path));
      if (written_.count(path)) continue;  // stored, or already reported as bad
      if (key.required)
        issues_.push_back({file_, 0, path, "", key.expected()});
      else if (key.has_default)
        scene_.values[path] = {key.default_value, "default", 0};
    }
    const SectionSpec* here = find_section(schema);
    if (here && here->named_children) {
      for (const auto& present : std::set<std::string>(scene_.sections))
        if (parent_of(present) == concrete) complete(present, join(schema, "*"));
      return;
    }
    for (const auto& section : scene_sections()) {
      if (parent_of(section.path) != schema) continue;
      const std::string path = join(concrete, last_segment(section.path));
      if (!scene_.sections.count(path)) {
        if (section.presence == Presence::Optional) continue;
        if (section.presence == Presence::Required) {
          issues_.push_back({file_, 0, path, "", "expected a table [" + path + "]"});
          continue;
        }
        scene_.sections.insert(path);
      }
      complete(path, section.path);
    }
  }

  std::string file_;
  std::set<std::string> overridden_;  // key paths --set gives, and the tables only --set brings in
  ResolvedScene scene_;
  std::set<std::string> written_;  // keys the scene (or --set) gives, valid or not
  std::vector<InputIssue> issues_;
};

// Plain names joined by dots (no empty segment).
bool is_key_path(const std::string& path)
{
  std::istringstream segments(path + ".");  // the added dot makes an empty last segment (a.b.) show
  std::string segment;
  while (std::getline(segments, segment, '.'))
    if (!is_plain_name(segment)) return false;
  return true;
}

// "--set a.b.c=VALUE": VALUE is read as a TOML value; text that is not one
// (e.g. bead) is taken as a string, so --set particles.material=bead works.
// Adds to `from_set` the key path and the tables the file did not have (a.b
// if only --set names it): a problem with one of them is reported as --set's.
void apply_override(Toml& root, const std::string& assignment, std::set<std::string>& from_set)
{
  const auto eq = assignment.find('=');
  const std::string path = eq == std::string::npos ? assignment : assignment.substr(0, eq);
  const std::string form = "expected KEY.PATH=VALUE with a dotted key path, e.g. simulation.time_step=1e-5";
  if (!is_key_path(path)) throw InputError(InputIssue{"--set", 0, "", "", form + ", not '" + assignment + "'"});
  if (eq == std::string::npos) throw InputError(InputIssue{"--set", 0, path, "", form});
  const std::string text = assignment.substr(eq + 1);
  Toml value;
  try {
    std::istringstream snippet("value = " + text + "\n");
    value = toml::parse<toml::discard_comments, std::map, std::vector>(snippet, "--set").as_table().at("value");
  } catch (const std::exception&) {
    value = Toml(text);
  }
  Toml* table = &root;
  std::istringstream segments(path);
  std::string segment, walked;
  std::vector<std::string> names;
  while (std::getline(segments, segment, '.')) names.push_back(segment);
  for (std::size_t i = 0; i + 1 < names.size(); ++i) {
    walked = join(walked, names[i]);
    auto& children = table->as_table();
    auto it = children.find(names[i]);
    if (it == children.end()) {
      it = children.emplace(names[i], Toml(typename Toml::table_type{})).first;
      from_set.insert(walked);
    }
    if (!it->second.is_table())
      throw InputError(InputIssue{"--set", 0, walked, describe_toml(it->second), "is a value, not a table, so " + path + " cannot be set"});
    table = &it->second;
  }
  table->as_table()[names.back()] = value;
  from_set.insert(path);
  // Of two keys that exclude each other, the one --set gives replaces the
  // file's other (--set simulation.time_step=1e-5 on a scene with
  // time_step_factor switches it over); both from --set stay an error.
  static const std::map<std::string, std::string> excludes{{"simulation.time_step", "time_step_factor"},
                                                          {"simulation.time_step_factor", "time_step"},
                                                          {"particles.count", "mass"},
                                                          {"particles.mass", "count"}};
  const auto other = excludes.find(path);
  if (other != excludes.end() && !from_set.count(join(walked, other->second))) table->as_table().erase(other->second);
}

std::string first_line(const std::string& text)
{
  const auto end = text.find('\n');
  return text.substr(0, end);
}

}  // namespace

ResolvedScene resolve_scene(const std::string& file, const std::vector<std::string>& overrides)
{
  // A directory opens as a stream but reads as nothing TOML can parse.
  std::error_code kind_error;
  if (std::filesystem::is_directory(file, kind_error))
    throw InputError(InputIssue{file, 0, "", "", "expected a readable TOML scene file; it is a directory"});
  std::ifstream stream(file, std::ios::binary);
  if (!stream)
    throw InputError(InputIssue{file, 0, "", "", "expected a readable TOML scene file; it cannot be opened"});
  Toml root;
  try {
    root = toml::parse<toml::discard_comments, std::map, std::vector>(stream, file);
  } catch (const toml::syntax_error& e) {
    // toml11 explains over several lines; the first names the problem.
    std::string reason = first_line(e.what());
    const auto tag = reason.find("] ");
    if (reason.rfind("[error]", 0) == 0 && tag != std::string::npos) reason = reason.substr(tag + 2);
    throw InputError(InputIssue{file, static_cast<int>(e.location().line()), "", "", "expected valid TOML: " + reason});
  }
  std::set<std::string> overridden;
  std::vector<InputIssue> malformed;  // every malformed --set, not only the first
  for (const auto& assignment : overrides) {
    try {
      apply_override(root, assignment, overridden);
    } catch (const InputError& e) {
      malformed.insert(malformed.end(), e.issues().begin(), e.issues().end());
    }
  }
  if (!malformed.empty()) throw InputError(malformed);
  return Validator(file, overridden).run(root);
}

}  // namespace millsim::scene
