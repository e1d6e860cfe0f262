#include "common/config/yaml_reader.h"

#include <gtest/gtest.h>

namespace usar::config {
namespace {

struct Dut {
  Errors errors;
  YAML::Node node;
  explicit Dut(const std::string& text) : node(YAML::Load(text)) {}
  MapReader reader() { return MapReader(node, "test.yaml", "", errors); }
};

TEST(YamlReader, ReadsTypedValuesWithinRange) {
  Dut dut("a: 1.5\nb: 3\nc: true\nd: hello\ne: [1, 2]\nf: [x, y]\n");
  double a = 0;
  int b = 0;
  bool c = false;
  std::string d;
  std::vector<double> e;
  std::vector<std::string> f;
  {
    auto m = dut.reader();
    m.get("a", a, Range{0, 2});
    m.get("b", b, IntRange{0, 10});
    m.get("c", c);
    m.get("d", d);
    m.get("e", e, Range{0, 5}, 2);
    m.get("f", f);
  }
  EXPECT_TRUE(dut.errors.empty()) << dut.errors.to_string();
  EXPECT_DOUBLE_EQ(a, 1.5);
  EXPECT_EQ(b, 3);
  EXPECT_TRUE(c);
  EXPECT_EQ(d, "hello");
  EXPECT_EQ(e, (std::vector<double>{1, 2}));
  EXPECT_EQ(f, (std::vector<std::string>{"x", "y"}));
}

TEST(YamlReader, AbsentKeysKeepDefaults) {
  Dut dut("{}");
  double a = 7;
  { dut.reader().get("a", a); }
  EXPECT_TRUE(dut.errors.empty());
  EXPECT_DOUBLE_EQ(a, 7);
}

TEST(YamlReader, UnknownKeyIsReportedWithSuggestionAndAllowedKeys) {
  Dut dut("speed: 1\nrobts: 3\n");
  {
    auto m = dut.reader();
    double speed = 0;
    int robots = 0;
    m.get("speed", speed);
    m.get("robots", robots);
  }
  ASSERT_EQ(dut.errors.problems().size(), 1u);
  const auto& p = dut.errors.problems()[0];
  EXPECT_EQ(p.file, "test.yaml");
  EXPECT_EQ(p.line, 2);
  EXPECT_NE(p.message.find("unknown key 'robts'"), std::string::npos);
  EXPECT_NE(p.message.find("did you mean 'robots'"), std::string::npos);
  EXPECT_NE(p.message.find("allowed here: robots, speed"), std::string::npos);
}

TEST(YamlReader, OutOfRangeNamesValueAndRange) {
  Dut dut("gain: -5\n");
  double gain = 1;
  { dut.reader().get("gain", gain, Range{0, 1000}); }
  ASSERT_EQ(dut.errors.problems().size(), 1u);
  EXPECT_EQ(dut.errors.problems()[0].key, "gain");
  EXPECT_NE(dut.errors.problems()[0].message.find("-5 is out of range (allowed: 0 .. 1000)"), std::string::npos);
  EXPECT_DOUBLE_EQ(gain, 1) << "a refused value must not be applied";
}

TEST(YamlReader, WrongTypesAreRefused) {
  Dut dut("n: fast\ni: 2.5\nb: maybe\nl: 3\ns: [1]\n");
  {
    auto m = dut.reader();
    double n = 0;
    int i = 0;
    bool b = false;
    std::vector<double> l;
    std::string s;
    m.get("n", n);
    m.get("i", i);
    m.get("b", b);
    m.get("l", l);
    m.get("s", s);
  }
  ASSERT_EQ(dut.errors.problems().size(), 5u) << dut.errors.to_string();
  EXPECT_NE(dut.errors.problems()[0].message.find("expected a number, got 'fast'"), std::string::npos);
  EXPECT_NE(dut.errors.problems()[1].message.find("expected a whole number, got '2.5'"), std::string::npos);
  EXPECT_NE(dut.errors.problems()[2].message.find("expected true or false"), std::string::npos);
  EXPECT_NE(dut.errors.problems()[3].message.find("expected a list of numbers"), std::string::npos);
  EXPECT_NE(dut.errors.problems()[4].message.find("expected a text value, got a list"), std::string::npos);
}

TEST(YamlReader, NonFiniteNumbersAreRefused) {
  Dut dut("a: .nan\nb: .inf\n");
  {
    auto m = dut.reader();
    double a = 0, b = 0;
    m.get("a", a);
    m.get("b", b);
  }
  EXPECT_EQ(dut.errors.problems().size(), 2u) << dut.errors.to_string();
}

enum class Colour { kRed, kBlue };

TEST(YamlReader, EnumQuotesTheBadValueAndListsAllowed) {
  Dut dut("colour: green\n");
  Colour c = Colour::kRed;
  { dut.reader().get_enum<Colour>("colour", c, {{"red", Colour::kRed}, {"blue", Colour::kBlue}}); }
  ASSERT_EQ(dut.errors.problems().size(), 1u);
  EXPECT_NE(dut.errors.problems()[0].message.find("'green' is not allowed (allowed: red, blue)"), std::string::npos);
}

TEST(YamlReader, NestedPathsAndNamedMaps) {
  Dut dut("outer:\n  items:\n    first: {x: 1}\n    second: {x: 2, y: 3}\n");
  std::vector<std::pair<std::string, double>> seen;
  {
    auto m = dut.reader();
    auto outer = m.map("outer");
    ASSERT_TRUE(outer.has_value());
    for (auto& [name, im] : outer->named_maps("items")) {
      double x = 0;
      im.get("x", x);
      seen.emplace_back(name, x);
    }
  }
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1].first, "second");
  ASSERT_EQ(dut.errors.problems().size(), 1u);
  EXPECT_EQ(dut.errors.problems()[0].key, "outer.items.second");
  EXPECT_NE(dut.errors.problems()[0].message.find("unknown key 'y'"), std::string::npos);
}

TEST(YamlReader, ThrowIfAnyListsEveryProblem) {
  Errors e;
  e.add({"a.yaml", 3, 1, "x.y", "bad"});
  e.add({"b.yaml", 0, 0, "z", "worse"});
  try {
    e.throw_if_any("invalid");
    FAIL();
  } catch (const ConfigError& err) {
    const std::string s = err.what();
    EXPECT_NE(s.find("a.yaml:3:1: x.y: bad"), std::string::npos);
    EXPECT_NE(s.find("b.yaml: z: worse"), std::string::npos);
  }
}

TEST(YamlReader, ClosestSuggestsOnlyNearMisses) {
  std::set<std::string, std::less<>> c{"robots", "speed", "transport"};
  EXPECT_EQ(closest("robts", c).value_or(""), "robots");
  EXPECT_EQ(closest("transprot", c).value_or(""), "transport");
  EXPECT_FALSE(closest("zzzzzzzz", c).has_value());
}

}  // namespace
}  // namespace usar::config
