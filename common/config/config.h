#pragma once
// YAML configuration loading whose every error names the file, the line and the field.
//
//   auto doc = config::load_file("configs/links/lan.yaml");
//   config::Node root = doc.root();
//   root.check_keys({"name", "uplink", "downlink"});
//   double delay_s = root["uplink"].required<double>("delay_s");
//
// Errors throw config::Error whose what() reads "FILE:LINE:COL: FIELD: MESSAGE".

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleprog::config {

/// A configuration error located in a file. line and column are 1-based (0 when unknown).
class Error : public std::runtime_error {
 public:
  Error(std::string file, int line, int column, std::string field, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string field_;
};

/// A YAML node that remembers its file and its dotted path from the root (e.g. "uplink.loss.p").
class Node {
 public:
  Node(std::shared_ptr<const std::string> file, YAML::Node node, std::string path);

  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& yaml() const { return node_; }
  int line() const { return node_.Mark().line + 1; }
  int column() const { return node_.Mark().column + 1; }

  bool has(const std::string& key) const;
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::size_t size() const { return node_.size(); }

  /// The child `key`. @throws Error "missing field" when absent.
  Node operator[](const std::string& key) const;
  /// The i-th element of a sequence. @throws Error when not a sequence or out of range.
  Node at(std::size_t i) const;
  /// Keys of a map, in file order. @throws Error when not a map.
  std::vector<std::string> keys() const;

  /// Throws Error naming the first key that is not in `allowed` ("unknown key 'x', expected one
  /// of ..."), or when this node is not a map.
  void check_keys(std::initializer_list<const char*> allowed) const;

  /// This node's value as T. @throws Error naming the expected type ("expected a number").
  template <typename T>
  T as() const;

  /// The child `key` as T. @throws Error if missing or of the wrong type.
  template <typename T>
  T required(const std::string& key) const {
    return (*this)[key].template as<T>();
  }
  /// The child `key` as T, or `fallback` when absent. @throws Error if present with the wrong type.
  template <typename T>
  T optional(const std::string& key, T fallback) const {
    return has(key) ? (*this)[key].template as<T>() : fallback;
  }

  /// Throws an Error located at this node.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::shared_ptr<const std::string> file_;
  YAML::Node node_;
  std::string path_;
};

/// A loaded YAML document.
class Document {
 public:
  Document(std::string file, YAML::Node root);
  Node root() const { return Node(file_, root_, ""); }
  const std::string& file() const { return *file_; }

 private:
  std::shared_ptr<const std::string> file_;
  YAML::Node root_;
};

/// Parses a YAML file. @throws Error with the file and line of a syntax error, or when the file
/// cannot be read.
Document load_file(const std::string& path);
/// Parses YAML text; `name` stands for the file in messages.
Document load_string(const std::string& text, const std::string& name);

// Specialisations of Node::as (numbers must be finite; see config.cpp).
template <> double Node::as<double>() const;
template <> int Node::as<int>() const;
template <> long long Node::as<long long>() const;
template <> unsigned Node::as<unsigned>() const;
template <> std::uint64_t Node::as<std::uint64_t>() const;
template <> bool Node::as<bool>() const;
template <> std::string Node::as<std::string>() const;
template <> std::vector<double> Node::as<std::vector<double>>() const;
template <> Eigen::Vector3d Node::as<Eigen::Vector3d>() const;
/// A list of [x, y, z] points.
template <> std::vector<Eigen::Vector3d> Node::as<std::vector<Eigen::Vector3d>>() const;

/// A file named in a config, relative to the config's directory `base_dir`: unchanged when it is
/// absolute or base_dir is empty.
std::string resolve_path(const std::string& base_dir, const std::string& file);

/// A finite number >= 0 at `key` (e.g. a delay); @throws Error otherwise.
double required_non_negative(const Node& node, const std::string& key);
/// A probability in [0, 1] at `key`, or `fallback` when absent; @throws Error otherwise.
double optional_probability(const Node& node, const std::string& key, double fallback);

}  // namespace teleprog::config
