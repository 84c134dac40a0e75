#include "common/config/config.h"

#include <fstream>
#include <limits>
#include <sstream>

namespace teleprog::config {
namespace {

std::string format_message(const std::string& file, int line, int column, const std::string& field,
                           const std::string& message) {
  std::ostringstream out;
  out << file;
  if (line > 0) out << ':' << line;
  if (line > 0 && column > 0) out << ':' << column;
  out << ": ";
  if (!field.empty()) out << field << ": ";
  out << message;
  return out.str();
}

std::string join_path(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "'" + node.Scalar() + "'";
}

// A map key as text. yaml-cpp's own as<std::string>() would throw "bad conversion" without the
// file's name for a key that is a list or a map ("[a, b]: 1").
std::string key_text(const std::string& file, const std::string& path, const YAML::Node& key) {
  if (!key.IsScalar()) {
    throw Error(file, key.Mark().line + 1, key.Mark().column + 1, path.empty() ? "(top)" : path,
                "expected a key (a plain name), found " + describe(key));
  }
  return key.Scalar();
}

}  // namespace

Error::Error(std::string file, int line, int column, std::string field, const std::string& message)
    : std::runtime_error(format_message(file, line, column, field, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_(std::move(field)) {}

Node::Node(std::shared_ptr<const std::string> file, YAML::Node node, std::string path)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

void Node::fail(const std::string& message) const {
  const bool located = node_.IsDefined() && node_.Mark().line >= 0;
  throw Error(*file_, located ? line() : 0, located ? column() : 0, path_.empty() ? "(top)" : path_,
              message);
}

bool Node::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

Node Node::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with field '" + key + "', found " + describe(node_));
  const YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) {
    throw Error(*file_, line(), column(), join_path(path_, key), "missing field");
  }
  return Node(file_, child, join_path(path_, key));
}

Node Node::at(std::size_t i) const {
  if (!node_.IsSequence()) fail("expected a list, found " + describe(node_));
  if (i >= node_.size()) fail("expected at least " + std::to_string(i + 1) + " elements");
  return Node(file_, node_[i], path_ + "[" + std::to_string(i) + "]");
}

std::vector<std::string> Node::keys() const {
  if (!node_.IsMap()) fail("expected a map, found " + describe(node_));
  std::vector<std::string> result;
  for (const auto& entry : node_) result.push_back(key_text(*file_, path_, entry.first));
  return result;
}

void Node::check_keys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail("expected a map, found " + describe(node_));
  for (const auto& entry : node_) {
    const std::string key = key_text(*file_, path_, entry.first);
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) {
      std::string expected;
      for (const char* name : allowed) expected += (expected.empty() ? "" : ", ") + std::string(name);
      const YAML::Mark mark = entry.first.Mark();
      throw Error(*file_, mark.line + 1, mark.column + 1, join_path(path_, key),
                  "unknown key '" + key + "' (expected one of: " + expected + ")");
    }
  }
}

template <>
double Node::as<double>() const {
  if (!node_.IsScalar()) fail("expected a number, found " + describe(node_));
  double value = 0;
  if (!YAML::convert<double>::decode(node_, value)) {
    fail("expected a number, found " + describe(node_));
  }
  if (!std::isfinite(value)) fail("expected a finite number, found " + describe(node_));
  return value;
}

template <>
long long Node::as<long long>() const {
  long long value = 0;
  if (!node_.IsScalar() || !YAML::convert<long long>::decode(node_, value)) {
    fail("expected an integer, found " + describe(node_));
  }
  return value;
}

template <>
int Node::as<int>() const {
  const long long value = as<long long>();
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    fail("integer out of range: " + std::to_string(value));
  }
  return static_cast<int>(value);
}

template <>
std::uint64_t Node::as<std::uint64_t>() const {
  const long long value = as<long long>();
  if (value < 0) fail("expected a non-negative integer, found " + std::to_string(value));
  return static_cast<std::uint64_t>(value);
}

template <>
unsigned Node::as<unsigned>() const {
  const std::uint64_t value = as<std::uint64_t>();
  if (value > std::numeric_limits<unsigned>::max()) fail("integer out of range");
  return static_cast<unsigned>(value);
}

template <>
bool Node::as<bool>() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) {
    fail("expected true or false, found " + describe(node_));
  }
  return value;
}

template <>
std::string Node::as<std::string>() const {
  if (!node_.IsScalar()) fail("expected a string, found " + describe(node_));
  return node_.Scalar();
}

template <>
std::vector<double> Node::as<std::vector<double>>() const {
  if (!node_.IsSequence()) fail("expected a list of numbers, found " + describe(node_));
  std::vector<double> result;
  for (std::size_t i = 0; i < node_.size(); ++i) result.push_back(at(i).as<double>());
  return result;
}

template <>
Eigen::Vector3d Node::as<Eigen::Vector3d>() const {
  const auto values = as<std::vector<double>>();
  if (values.size() != 3) {
    fail("expected a list of 3 numbers, found " + std::to_string(values.size()));
  }
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

template <>
std::vector<Eigen::Vector3d> Node::as<std::vector<Eigen::Vector3d>>() const {
  if (!node_.IsSequence()) fail("expected a list of [x, y, z] points");
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < node_.size(); ++i) points.push_back(at(i).as<Eigen::Vector3d>());
  return points;
}

std::string resolve_path(const std::string& base_dir, const std::string& file) {
  if (file.empty() || file[0] == '/' || base_dir.empty()) return file;
  return base_dir + "/" + file;
}

double required_non_negative(const Node& node, const std::string& key) {
  const Node child = node[key];
  const double value = child.as<double>();
  if (value < 0) child.fail("expected a value >= 0, found " + std::to_string(value));
  return value;
}

double optional_probability(const Node& node, const std::string& key, double fallback) {
  if (!node.has(key)) return fallback;
  const Node child = node[key];
  const double value = child.as<double>();
  if (value < 0 || value > 1) {
    child.fail("expected a probability in [0, 1], found " + std::to_string(value));
  }
  return value;
}

Document::Document(std::string file, YAML::Node root)
    : file_(std::make_shared<const std::string>(std::move(file))), root_(std::move(root)) {}

Document load_string(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) {
      throw Error(name, 0, 0, "", "empty document");
    }
    return Document(name, root);
  } catch (const YAML::Exception& e) {
    throw Error(name, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
}

Document load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, 0, 0, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path);
}

}  // namespace teleprog::config
