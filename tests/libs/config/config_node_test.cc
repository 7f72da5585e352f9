#include "triprtd/config/config_node.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace triprtd::config {
namespace {

ConfigNode Load(const char* text) {
  Result<ConfigNode> node = ConfigNode::LoadString(text, "test.yaml");
  EXPECT_TRUE(node.has_value());
  return *node;
}

std::string ErrorOf(const ConfigNode& node, auto&& fn) {
  Result<int> result = ParseConfig([&] {
    fn(node);
    return 0;
  });
  EXPECT_FALSE(result.has_value());
  const std::string message = result ? std::string() : result.error().message;
  return message;
}

TEST(ConfigTest, ReadsTypedValuesWithDefaults) {
  const ConfigNode root = Load("a: {x: 1.5, n: 3, flag: true, name: hello, v: [1, 2, 3]}\n");
  const ConfigNode a = root.Child("a");
  EXPECT_DOUBLE_EQ(a.GetDouble("x"), 1.5);
  EXPECT_EQ(a.GetInt("n"), 3);
  EXPECT_TRUE(a.GetBoolOr("flag", false));
  EXPECT_EQ(a.GetString("name"), "hello");
  EXPECT_EQ(a.GetDoubles("v", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(a.GetDoubleOr("missing", 7.0), 7.0);
  EXPECT_EQ(a.path(), "a");
}

TEST(ConfigTest, MissingKeyNamesFileLineAndPath) {
  const ConfigNode root = Load("outer:\n  inner:\n    x: 1\n");
  const std::string message =
      ErrorOf(root, [](const ConfigNode& n) { n.Child("outer").Child("inner").GetDouble("y"); });
  EXPECT_NE(message.find("test.yaml:3"), std::string::npos) << message;
  EXPECT_NE(message.find("outer.inner.y: missing"), std::string::npos) << message;
}

TEST(ConfigTest, WrongTypeAndRangeAreReported) {
  const ConfigNode root = Load("x: abc\ny: -2\nz: .nan\nv: [1, two]\n");
  EXPECT_NE(ErrorOf(root, [](const ConfigNode& n) { n.GetDouble("x"); }).find("expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(root, [](const ConfigNode& n) { n.GetPositive("y"); }).find("must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(root, [](const ConfigNode& n) { n.GetDouble("z"); }).find("finite"),
            std::string::npos);
  EXPECT_NE(ErrorOf(root, [](const ConfigNode& n) { n.GetDoubleIn("y", 0, 1); }).find("[0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(root, [](const ConfigNode& n) { n.GetDoubles("v"); }).find("entry 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf(root, [](const ConfigNode& n) { n.GetDoubles("v", 3); }).find("expected 3"),
            std::string::npos);
}

TEST(ConfigTest, UnknownKeysAreRejectedWithTheAllowedList) {
  const ConfigNode root = Load("mas: 1\nlength: 2\n");
  const std::string message = ErrorOf(root, [](const ConfigNode& n) {
    n.RejectUnknownKeys({"mass", "length"});
  });
  EXPECT_NE(message.find("mas: unknown key"), std::string::npos) << message;
  EXPECT_NE(message.find("mass, length"), std::string::npos) << message;
}

// A sequence or mapping as a key is an error value, not an exception out of the loader
// (found by the config fuzzers; their seed tests/fixtures/fuzz/simulate_sequence_key.yaml).
TEST(ConfigTest, AKeyThatIsASequenceOrMappingIsRefused) {
  const ConfigNode root = Load("model: {params_file: p.yaml, [1.5, 2]: x}\n{a: 1}: 2\n");
  std::string message = ErrorOf(
      root, [](const ConfigNode& n) { n.Child("model").RejectUnknownKeys({"params_file"}); });
  EXPECT_NE(message.find("test.yaml:1: model: a key must be a name"), std::string::npos) << message;
  message = ErrorOf(root, [](const ConfigNode& n) { (void)n.Keys(); });
  EXPECT_NE(message.find("test.yaml:2: a key must be a name"), std::string::npos) << message;
}

TEST(ConfigTest, LoadFileFailuresNameTheFile) {
  Result<ConfigNode> missing = ConfigNode::LoadFile("/nonexistent/dir/x.yaml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("/nonexistent/dir/x.yaml"), std::string::npos);
  Result<ConfigNode> bad = ConfigNode::LoadString("a: [1, 2\nb: 3", "broken.yaml");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("broken.yaml"), std::string::npos);
}

TEST(ConfigNodeTest, SequenceEntriesNameTheirIndexAndDumpIsStable) {
  const ConfigNode root = Load("services:\n  - {name: a}\n  - {name: b, args: [x, {i}]}\n");
  const ConfigNode list = root.Child("services");
  ASSERT_TRUE(list.IsSequence());
  ASSERT_EQ(list.Size(), 2u);
  EXPECT_TRUE(list.Entry(1).IsMap());
  EXPECT_EQ(list.Entry(1).GetString("name"), "b");
  const std::string error =
      ErrorOf(list.Entry(1), [](const ConfigNode& n) { (void)n.GetStringsOr("args", "quote it"); });
  EXPECT_NE(error.find("test.yaml:3: services[1].args: entry 1: expected a string (quote it)"),
            std::string::npos)
      << error;
  EXPECT_EQ(list.Entry(0).GetStringsOr("args"), std::vector<std::string>{}) << "absent: empty";
  EXPECT_NE(
      ErrorOf(list, [](const ConfigNode& n) { (void)n.Entry(2); }).find("services: has no entry 2"),
      std::string::npos);
  EXPECT_EQ(root.Child("services").Dump(), list.Dump()) << "the same node emits the same text";
  EXPECT_EQ(Load("a: 1\n").Dump(), "a: 1");
}

}  // namespace
}  // namespace triprtd::config

namespace triprtd::config {
namespace {

TEST(DeriveConfigTest, ReplacesExistingKeysOnlyAndKeepsTheRest) {
  const std::filesystem::path base = std::filesystem::temp_directory_path() / "derive_base.yaml";
  {
    std::ofstream out(base);
    out << "gaits:\n  step_lengths: {min: 0.30, max: 0.55, count: 10}  # a comment\n"
        << "targetsets:\n  grid: 29\n  k_extension: 0.2\n";
  }
  Result<std::string> text =
      DeriveConfigText(base, {"gaits.step_lengths.count=2", "targetsets.grid=9"});
  ASSERT_TRUE(text) << text.error().message;
  Result<ConfigNode> derived = ConfigNode::LoadString(*text, "derived");
  ASSERT_TRUE(derived) << derived.error().message;
  EXPECT_EQ(derived->Child("gaits").Child("step_lengths").GetInt("count"), 2);
  EXPECT_DOUBLE_EQ(derived->Child("gaits").Child("step_lengths").GetDouble("max"), 0.55);
  EXPECT_EQ(derived->Child("targetsets").GetInt("grid"), 9);
  EXPECT_DOUBLE_EQ(derived->Child("targetsets").GetDouble("k_extension"), 0.2);

  Result<std::string> typo = DeriveConfigText(base, {"targetsets.gird=9"});
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("targetsets.gird: no such key"), std::string::npos)
      << typo.error().message;
  EXPECT_FALSE(DeriveConfigText(base, {"targetsets.grid"}));        // no value
  EXPECT_FALSE(DeriveConfigText(base, {"targetsets.grid=[1, 2"}));  // not YAML
  EXPECT_FALSE(DeriveConfigText(base.string() + ".missing", {"a=1"}));
  std::filesystem::remove(base);
}

}  // namespace
}  // namespace triprtd::config
