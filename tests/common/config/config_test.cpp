#include "common/config/config.h"

#include <gtest/gtest.h>

namespace teleprog::config {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsTypedFields) {
  const auto doc = load_string("a: 1.5\nb: true\nc: [1, 2, 3]\nname: x\n", "t.yaml");
  const Node root = doc.root();
  EXPECT_EQ(root.required<double>("a"), 1.5);
  EXPECT_TRUE(root.required<bool>("b"));
  EXPECT_TRUE(root.required<Eigen::Vector3d>("c").isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(root.required<std::string>("name"), "x");
  EXPECT_EQ(root.optional<int>("missing", 7), 7);
}

TEST(Config, ReadsListsOfPointsAndNamesTheBadPoint) {
  const auto doc = load_string("p: [[0, 0, 1], [1, 2, 3]]\nq: [[0, 0, 1], [1, 2]]\nr: 4\n", "t.yaml");
  const auto points = doc.root().required<std::vector<Eigen::Vector3d>>("p");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_TRUE(points[1].isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(error_of([&] { doc.root().required<std::vector<Eigen::Vector3d>>("q"); }),
            "t.yaml:2:16: q[1]: expected a list of 3 numbers, found 2");
  EXPECT_EQ(error_of([&] { doc.root().required<std::vector<Eigen::Vector3d>>("r"); }),
            "t.yaml:3:4: r: expected a list of [x, y, z] points");
}

TEST(Config, FilesNamedInAConfigAreRelativeToItsDirectoryUnlessAbsolute) {
  EXPECT_EQ(resolve_path("scenarios", "meshes/a.obj"), "scenarios/meshes/a.obj");
  EXPECT_EQ(resolve_path("scenarios", "/abs/a.obj"), "/abs/a.obj");
  EXPECT_EQ(resolve_path("", "a.obj"), "a.obj");
  EXPECT_EQ(resolve_path("scenarios", ""), "");
}

TEST(Config, MissingFieldNamesFileLineAndDottedField) {
  const auto doc = load_string("uplink:\n  jitter_s: 0.1\n", "links/x.yaml");
  EXPECT_EQ(error_of([&] { doc.root()["uplink"].required<double>("delay_s"); }),
            "links/x.yaml:2:3: uplink.delay_s: missing field");
}

TEST(Config, AKeyThatIsAListOrAMapIsAnErrorNamingTheFileNotYamlCppsBadConversion) {
  const auto doc = load_string("uplink: {delay_s: 1, [x]: 2}\n{a: 1}: 3\n", "k.yaml");
  EXPECT_EQ(error_of([&] { doc.root()["uplink"].check_keys({"delay_s"}); }),
            "k.yaml:1:22: uplink: expected a key (a plain name), found a list");
  EXPECT_EQ(error_of([&] { doc.root().keys(); }), "k.yaml:2:1: (top): expected a key (a plain name), found a map");
}

TEST(Config, WrongTypeNamesTheValueFound) {
  const auto doc = load_string("uplink:\n  delay_s: soon\n", "x.yaml");
  EXPECT_EQ(error_of([&] { doc.root()["uplink"].required<double>("delay_s"); }),
            "x.yaml:2:12: uplink.delay_s: expected a number, found 'soon'");
}

TEST(Config, UnknownKeyIsRejectedWithTheKeysExpected) {
  const auto doc = load_string("delay_s: 1\ndelai_s: 2\n", "x.yaml");
  EXPECT_EQ(error_of([&] { doc.root().check_keys({"delay_s", "jitter_s"}); }),
            "x.yaml:2:1: delai_s: unknown key 'delai_s' (expected one of: delay_s, jitter_s)");
}

TEST(Config, NegativeAndOutOfRangeValuesAreRejected) {
  const auto doc = load_string("d: -1\np: 1.5\n", "x.yaml");
  EXPECT_EQ(error_of([&] { required_non_negative(doc.root(), "d"); }),
            "x.yaml:1:4: d: expected a value >= 0, found -1.000000");
  EXPECT_NE(error_of([&] { optional_probability(doc.root(), "p", 0); }).find("probability"),
            std::string::npos);
}

TEST(Config, NonFiniteNumbersAreRejected) {
  const auto doc = load_string("a: .nan\nb: .inf\n", "x.yaml");
  EXPECT_NE(error_of([&] { doc.root().required<double>("a"); }).find("finite"), std::string::npos);
  EXPECT_NE(error_of([&] { doc.root().required<double>("b"); }).find("finite"), std::string::npos);
}

TEST(Config, SyntaxErrorsCarryTheLine) {
  EXPECT_EQ(error_of([] { load_string("a: [1, 2\nb: 3\n", "bad.yaml"); }).rfind("bad.yaml:", 0),
            0u);
  EXPECT_EQ(error_of([] { load_file("/nonexistent/file.yaml"); }),
            "/nonexistent/file.yaml: cannot open file");
}

}  // namespace
}  // namespace teleprog::config
