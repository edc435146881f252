// JSON load/save of the cell (the edge of the core: nothing else sees JSON). Strict: every member
// is required, unknown members and duplicate keys are rejected, and each error names the JSON
// pointer. Reader and writer walk the field table (cell_fields.cpp); nothing here lists members.
#include "pickline/cell/cell_json.hpp"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/common/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "pickline/cell/cell_fields.hpp"

namespace pickline::cell {

namespace {

using ordered = nlohmann::ordered_json;
using json = nlohmann::json;

//! Deepest nesting a cell file may have (the schema needs 4; a file is refused long before a
//! recursive walk of the input could exhaust the stack).
constexpr std::size_t kMaxDepth = 32;
//! Largest cell file read [bytes] (1000 place points take ~100 kB).
constexpr std::uintmax_t kMaxFileBytes = 16u << 20;

// Thrown inside this file only, caught by parse_cell_json(): carries the error.
struct ReadError {
  Validation error;
  bool file_terms{false};  // the pointer is the file's already (no mapping of migrated names)
};

[[noreturn]] void fail(Validation v) { throw ReadError{std::move(v)}; }
[[noreturn]] void fail(const std::string& pointer, const std::string& message) {
  fail(Validation::invalid(pointer, message));
}

std::string shown(const std::string& pointer) { return pointer.empty() ? "/" : escape_text(pointer, 200); }

// JSON pointer token escaping (RFC 6901).
std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out.push_back(c);
  }
  return out;
}

// ---- parsing: nlohmann's DOM builder behind a SAX filter that knows where it is ------------

// Forwards every event to the DOM builder and tracks the JSON pointer of the value being read,
// so that nesting that is too deep, a duplicate key and a number out of range are reported with
// their pointer (and never by echoing the input).
class TrackingSax {
 public:
  explicit TrackingSax(json& root) : dom_(root, false) {}

  bool null() { return element() && dom_.null(); }
  bool boolean(bool v) { return element() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return element() && dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return element() && dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const std::string& s) { return element() && dom_.number_float(v, s); }
  bool string(std::string& v) { return element() && dom_.string(v); }
  bool binary(json::binary_t& v) { return element() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  bool key(std::string& k) {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) {
      error_ = Validation::invalid(path(), fmt::format("{} is a duplicate key (each member may appear once)",
                                                       shown(path())));
      return false;
    }
    return dom_.key(k);
  }
  bool parse_error(std::size_t position, const std::string& /*last_token*/, const nlohmann::detail::exception& ex) {
    // The value being read has not been counted yet: its pointer is the pending one.
    const std::string p = pending_path();
    if (ex.id == 406)  // number overflow, e.g. 1e400
      error_ = Validation::invalid(
          p.empty() ? "/" : p,
          fmt::format("{} must be a finite number (at most about 1.8e308 in magnitude), got a number that overflows "
                      "a double (byte {})",
                      shown(p), position));
    else
      error_ = Validation::invalid("/", fmt::format("not valid JSON at byte {} (near {}): {}", position, shown(p),
                                                    escape_text(ex.what(), 200)));
    return false;
  }

  [[nodiscard]] const Validation& error() const { return error_; }

 private:
  struct Frame {
    bool is_array{false};
    std::size_t count{0};  // array: elements seen
    std::string key;       // object: the key of the member being read
    std::set<std::string> keys;
  };

  // A value starts: in an array it is the next element.
  bool element() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().count;
    return true;
  }
  bool open(bool is_array) {
    element();
    if (frames_.size() >= kMaxDepth) {
      error_ = Validation::invalid(path(), fmt::format("{} is nested more than {} levels deep (a cell file needs 4)",
                                                       shown(path()), kMaxDepth));
      return false;
    }
    frames_.push_back({is_array, 0, {}, {}});
    return true;
  }
  // Pointer of the value being read (the last element or member started).
  [[nodiscard]] std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      p += '/';
      p += f.is_array ? std::to_string(f.count == 0 ? 0 : f.count - 1) : pointer_token(f.key);
    }
    return p;
  }
  // Pointer of a value that has been lexed but not reported (array element not yet counted).
  [[nodiscard]] std::string pending_path() const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool last = i + 1 == frames_.size();
      p += '/';
      p += f.is_array ? std::to_string(last ? f.count : f.count - 1) : pointer_token(f.key);
    }
    return p;
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<Frame> frames_;
  Validation error_;
};

// ---- the schema: a tree of the table's pointers ------------------------------------------

struct Node {
  enum class Kind { Object, Array, Leaf, Optional, List };
  std::string name;           // member name or array index
  std::string pattern;        // pointer with "*" for list indices
  Kind kind{Kind::Object};
  std::vector<Node> children;
  const CellField* field{nullptr};
  const CellGroup* group{nullptr};
  int since{1};  // the earliest `since` of the fields below
};

bool is_index(std::string_view token) {
  return !token.empty() && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string> tokens_of(std::string_view pointer) {
  std::vector<std::string> out;
  std::size_t pos = 1;
  while (pos <= pointer.size()) {
    const std::size_t next = pointer.find('/', pos);
    out.emplace_back(pointer.substr(pos, next == std::string_view::npos ? std::string_view::npos : next - pos));
    if (next == std::string_view::npos) break;
    pos = next + 1;
  }
  return out;
}

Node build_schema() {
  Node root;
  root.kind = Node::Kind::Object;
  for (const CellField& f : cell_fields()) {
    const auto tokens = tokens_of(f.pointer);
    Node* n = &root;
    std::string pattern;
    for (std::size_t t = 0; t < tokens.size(); ++t) {
      pattern += "/" + tokens[t];
      auto it = std::find_if(n->children.begin(), n->children.end(), [&](const Node& c) { return c.name == tokens[t]; });
      if (it == n->children.end()) {
        Node child;
        child.name = tokens[t];
        child.pattern = pattern;
        child.since = f.since;
        if (t + 1 == tokens.size()) {
          child.kind = Node::Kind::Leaf;
          child.field = &f;
        } else if (const CellGroup* g = find_cell_group(pattern)) {
          child.group = g;
          child.kind = g->kind == CellGroup::Kind::List ? Node::Kind::List : Node::Kind::Optional;
          child.since = std::min(child.since, g->since);
        } else {
          child.kind = is_index(tokens[t + 1]) ? Node::Kind::Array : Node::Kind::Object;
        }
        n->children.push_back(std::move(child));
        it = std::prev(n->children.end());
      }
      it->since = std::min(it->since, f.since);
      n = &*it;
    }
  }
  return root;
}

const Node& schema() {
  static const Node root = build_schema();
  return root;
}

std::string type_of(const json& v) {
  if (v.is_number()) return fmt::format("number {}", format_value(v.get<double>()));
  if (v.is_string()) return fmt::format("string \"{}\"", escape_text(v.get_ref<const std::string&>()));
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.type_name();  // null, object, array: never their contents
}

// ---- reading ------------------------------------------------------------------------------

class Reader {
 public:
  Reader(Cell& cell, int version) : cell_(cell), version_(version) {}

  void read(const Node& node, const json& v, const std::string& p, std::size_t index) {
    switch (node.kind) {
      case Node::Kind::Object:
        read_object(node, v, p, index);
        return;
      case Node::Kind::Optional:
        if (v.is_null()) {
          node.group->resize(cell_, 0);
          return;
        }
        node.group->resize(cell_, 1);
        read_object(node, v, p, index);
        return;
      case Node::Kind::List: {
        const Node& item = node.children.front();
        if (!v.is_array())
          fail(Validation::invalid(FieldName{p, node.group->label, {}}, type_of(v), "an array of objects"));
        if (v.size() < node.group->min_items || v.size() > node.group->max_items)
          fail(Validation::invalid(FieldName{p, node.group->label, {}}, fmt::format("{} items", v.size()),
                                   fmt::format("{} to {} items", node.group->min_items, node.group->max_items)));
        node.group->resize(cell_, v.size());
        for (std::size_t i = 0; i < v.size(); ++i) read_object(item, v[i], fmt::format("{}/{}", p, i), i);
        return;
      }
      case Node::Kind::Array: {
        const bool numbers = node.children.front().kind == Node::Kind::Leaf;
        const std::string want = fmt::format("an array of {} {}", node.children.size(), numbers ? "numbers" : "objects");
        if (!v.is_array()) fail(Validation::invalid(FieldName{p, {}, {}}, type_of(v), want));
        if (v.size() != node.children.size())
          fail(Validation::invalid(FieldName{p, {}, {}}, fmt::format("{} elements", v.size()), want));
        for (std::size_t i = 0; i < node.children.size(); ++i)
          read(node.children[i], v[i], fmt::format("{}/{}", p, i), index);
        return;
      }
      case Node::Kind::Leaf:
        read_leaf(*node.field, v, p, index);
        return;
    }
  }

 private:
  void read_object(const Node& node, const json& v, const std::string& p, std::size_t index) {
    if (!v.is_object()) fail(Validation::invalid(FieldName{shown(p), {}, {}}, type_of(v), "an object"));
    for (auto it = v.begin(); it != v.end(); ++it) {
      const bool known = std::any_of(node.children.begin(), node.children.end(),
                                     [&](const Node& c) { return c.name == it.key() && c.since <= version_; });
      if (!known) {
        std::string allowed;
        for (const Node& c : node.children)
          if (c.since <= version_) allowed += (allowed.empty() ? "" : ", ") + c.name;
        const std::string q = escape_text(p + "/" + pointer_token(it.key()), 200);
        fail(q, fmt::format("{} is not a member of {} (allowed: {})", q, shown(p), allowed));
      }
    }
    for (const Node& c : node.children) {
      if (c.since > version_) continue;  // newer member: keeps its default
      const std::string q = p + "/" + c.name;
      const auto it = v.find(c.name);
      if (it == v.end()) fail(q, fmt::format("{} is missing", q));
      read(c, *it, q, index);
    }
  }

  void read_leaf(const CellField& f, const json& v, const std::string& p, std::size_t index) {
    const FieldName name{p, f.label, f.unit};
    switch (f.kind) {
      case FieldKind::Number:
        if (!v.is_number()) fail(Validation::invalid(name, type_of(v), "a number"));
        f.set(cell_, index, v.get<double>());
        return;
      case FieldKind::Integer: {
        if (!v.is_number_integer()) fail(Validation::invalid(name, type_of(v), "an integer"));
        const double d = v.get<double>();
        if (!f.range.contains(d)) {
          const std::string r = f.range.text();
          fail(Validation::invalid(name, format_value(d), fmt::format("an integer in {}", r), r));
        }
        f.set(cell_, index, d);
        return;
      }
      case FieldKind::Text:
        if (!v.is_string()) fail(Validation::invalid(name, type_of(v), "a string"));
        f.set_text(cell_, v.get<std::string>());
        return;
      case FieldKind::Choice: {
        std::string allowed;
        for (auto c : f.choices) allowed += fmt::format("{}\"{}\"", allowed.empty() ? "" : ", ", c);
        const std::string rule = f.choices.size() == 1 ? allowed : "one of " + allowed;
        if (!v.is_string()) fail(Validation::invalid(name, type_of(v), rule));
        const auto& s = v.get_ref<const std::string&>();
        for (std::size_t k = 0; k < f.choices.size(); ++k)
          if (s == f.choices[k]) {
            f.set(cell_, index, static_cast<double>(k));
            return;
          }
        fail(Validation::invalid(name, fmt::format("\"{}\"", escape_text(s)), rule));
      }
    }
  }

  Cell& cell_;
  int version_;
};

// Old pointers of a file of `version` for the names the table uses now (docs/cell-format.md,
// "Versions").
void migrate(json& root, int version) {
  for (const CellRename& r : cell_renames()) {
    if (version >= r.version) continue;
    const auto slash = r.old_pointer.rfind('/');
    const json::json_pointer parent_ptr{std::string(r.old_pointer.substr(0, slash))};
    if (!root.contains(parent_ptr)) continue;  // the reader reports the missing parent
    json& parent = root[parent_ptr];
    if (!parent.is_object()) continue;
    const std::string old_key(r.old_pointer.substr(slash + 1));
    const std::string new_key(r.new_pointer.substr(r.new_pointer.rfind('/') + 1));
    if (parent.contains(new_key))
      throw ReadError{Validation::invalid(std::string(r.new_pointer),
                                          fmt::format("{} is not a member of a version {} file (version {} renamed "
                                                      "{} to it)",
                                                      r.new_pointer, version, r.version, r.old_pointer)),
                      true};
    if (auto it = parent.find(old_key); it != parent.end()) {
      json value = std::move(*it);
      parent.erase(old_key);
      parent[new_key] = std::move(value);
    }
  }
}

// An error about a migrated member names the pointer the file uses.
Validation in_file_terms(Validation v, int version) {
  for (const CellRename& r : cell_renames()) {
    if (version >= r.version) continue;
    const std::string& np = v.field;
    if (np == r.new_pointer || np.rfind(std::string(r.new_pointer) + "/", 0) == 0) {
      v.field.replace(0, r.new_pointer.size(), r.old_pointer);
      if (v.rule.empty()) {
        if (const auto at = v.message.find(r.new_pointer); at != std::string::npos)
          v.message.replace(at, r.new_pointer.size(), r.old_pointer);
      } else {
        v.render();
      }
    }
  }
  return v;
}

Cell read_cell(json& j) {
  if (!j.is_object()) fail("/", fmt::format("/ must be an object (a cell file), got {}", type_of(j)));
  // Format and version first: they decide how the rest is read.
  const CellField* format = find_cell_field("/format");
  const CellField* version = find_cell_field("/version");
  Cell cell;
  for (const CellField* f : {format, version}) {
    const auto it = j.find(std::string(f->pointer.substr(1)));
    if (it == j.end()) fail(std::string(f->pointer), fmt::format("{} is missing", f->pointer));
  }
  Reader probe(cell, kCellFormatVersion);
  const Node& root = schema();
  for (const Node& c : root.children) {
    if (c.field != format && c.field != version) continue;
    try {
      probe.read(c, j.at(c.name), c.pattern, 0);
    } catch (ReadError& e) {
      if (c.field == version && !e.error.rule.empty() && !e.error.range.empty()) {
        e.error.rule += fmt::format(" (this build reads versions 1 to {})", kCellFormatVersion);
        e.error.render();
      }
      throw;
    }
  }
  const int file_version = cell.version;
  migrate(j, file_version);
  // /workbench is the GUI's document state (effector, workpiece, v_s, v_e, L: docs/cell-format.md).
  // It belongs to the application, not to the cell: every reader of cells accepts it and the core
  // ignores its contents (the GUI validates them), so a file saved by the GUI runs in the CLI.
  if (const auto it = j.find("workbench"); it != j.end()) {
    if (!it->is_object())
      fail("/workbench", fmt::format("/workbench must be an object (the workbench's document state), got {}",
                                     type_of(*it)));
    j.erase(it);
  }
  // /camera/calibration (optional): the camera's calibration object, exactly the inner object of a
  // calibration file (camera/calibration_json.hpp), read by that parser with this pointer prefix.
  std::optional<camera::Calibration> calibration;
  if (const auto cam = j.find("camera"); cam != j.end() && cam->is_object()) {
    if (const auto it = cam->find("calibration"); it != cam->end()) {
      if (!it->is_object())
        fail("/camera/calibration",
             fmt::format("/camera/calibration must be an object (a camera calibration), got {}", type_of(*it)));
      const auto parsed = camera::parse_calibration_object_json(it->dump(), "/camera/calibration");
      if (!parsed.ok()) fail(parsed.error);
      calibration = parsed.calibration;
      cam->erase(it);
    }
  }
  Reader reader(cell, file_version);
  reader.read(root, j, "", 0);
  cell.camera.calibration = calibration;
  cell.version = kCellFormatVersion;  // in memory a cell is always of the current version
  return cell;
}

// ---- writing ------------------------------------------------------------------------------

ordered write(const Node& node, const Cell& cell, std::size_t index) {
  switch (node.kind) {
    case Node::Kind::Object: {
      ordered o = ordered::object();
      for (const Node& c : node.children) o[c.name] = write(c, cell, index);
      return o;
    }
    case Node::Kind::Optional: {
      if (node.group->size(cell) == 0) return ordered();
      ordered o = ordered::object();
      for (const Node& c : node.children) o[c.name] = write(c, cell, index);
      return o;
    }
    case Node::Kind::List: {
      ordered a = ordered::array();
      const std::size_t n = node.group->size(cell);
      for (std::size_t i = 0; i < n; ++i) a.push_back(write(node.children.front(), cell, i));
      return a;
    }
    case Node::Kind::Array: {
      ordered a = ordered::array();
      for (const Node& c : node.children) a.push_back(write(c, cell, index));
      return a;
    }
    case Node::Kind::Leaf: {
      const CellField& f = *node.field;
      switch (f.kind) {
        case FieldKind::Number: return f.get(cell, index);
        case FieldKind::Integer: return static_cast<long long>(f.get(cell, index));
        case FieldKind::Text: return f.get_text(cell);
        case FieldKind::Choice: {
          const auto k = static_cast<std::size_t>(f.get(cell, index));
          return std::string(f.choices[std::min(k, f.choices.size() - 1)]);
        }
      }
    }
  }
  return ordered();
}

}  // namespace

CellLoadResult parse_cell_json(std::string_view text) {
  CellLoadResult result;
  json j;
  TrackingSax sax(j);
  const bool parsed = json::sax_parse(text.begin(), text.end(), &sax);
  if (!parsed) {
    result.error = sax.error().ok() ? Validation::invalid("/", "not valid JSON") : sax.error();
    return result;
  }
  int file_version = kCellFormatVersion;
  try {
    if (j.is_object())
      if (auto it = j.find("version"); it != j.end() && it->is_number_integer())
        file_version = static_cast<int>(std::clamp<long long>(it->get<long long>(), 0, kCellFormatVersion));
    Cell cell = read_cell(j);
    if (auto v = cell.validate(); !v.ok()) {
      result.error = in_file_terms(std::move(v), file_version);
      return result;
    }
    result.cell = std::move(cell);
  } catch (const ReadError& e) {
    result.error = e.file_terms ? e.error : in_file_terms(e.error, file_version);
  } catch (const json::exception& e) {
    // Should not happen (types are checked before every access); report rather than crash.
    result.error = Validation::invalid("/", fmt::format("invalid cell: {}", escape_text(e.what(), 200)));
  }
  return result;
}

CellLoadResult load_cell_file(const std::filesystem::path& path) {
  CellLoadResult result;
  const std::string shown_path = escape_text(path.string(), 400);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    result.error = Validation::invalid("file", fmt::format("cannot read cell file '{}': no such file", shown_path));
    return result;
  }
  if (std::filesystem::is_directory(status)) {
    result.error =
        Validation::invalid("file", fmt::format("cannot read cell file '{}': it is a directory, not a file", shown_path));
    return result;
  }
  if (std::filesystem::is_regular_file(status)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxFileBytes) {
      result.error = Validation::invalid(
          "file", fmt::format("cannot read cell file '{}': {} bytes is more than the {} bytes a cell file may have",
                              shown_path, size, kMaxFileBytes));
      return result;
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    result.error = Validation::invalid("file", fmt::format("cannot read cell file '{}'", shown_path));
    return result;
  }
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes) {
      result.error = Validation::invalid(
          "file", fmt::format("cannot read cell file '{}': more than the {} bytes a cell file may have", shown_path,
                              kMaxFileBytes));
      return result;
    }
  }
  if (in.bad()) {
    result.error = Validation::invalid("file", fmt::format("cannot read cell file '{}': read error", shown_path));
    return result;
  }
  result = parse_cell_json(text);
  if (!result.ok()) result.error.message = fmt::format("{}: {}", shown_path, result.error.message);
  return result;
}

std::string to_json_text(const Cell& cell) {
  ordered j = write(schema(), cell, 0);
  if (cell.camera.calibration)
    j["camera"]["calibration"] = ordered::parse(camera::to_json_object_text(*cell.camera.calibration));
  return j.dump(2) + "\n";
}

Validation save_cell_file(const Cell& cell, const std::filesystem::path& path) {
  if (auto v = cell.validate(); !v.ok()) return v;
  // Atomic (temporary + fsync + rename, pickline::write_file_atomic): a failed save keeps the old
  // cell file, never a fragment.
  const WriteResult written = write_file_atomic(path, to_json_text(cell));
  if (!written.ok()) return Validation::invalid("file", "cell file: " + escape_text(written.message, 400));
  return Validation::valid();
}

std::string default_cell_json() { return to_json_text(default_cell()); }

}  // namespace pickline::cell
