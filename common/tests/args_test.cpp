// The command-line parser: flags with values, repeatable flags, positionals,
// --help, and errors that name the bad flag and what is allowed.
#include <gtest/gtest.h>

#include "common/core/args.h"

namespace usar::cli {
namespace {

struct Parsed {
  std::string out = "default";
  int count = 1;
  double rate = 0.5;
  bool quiet = false;
  std::vector<std::string> sets, files;
  std::vector<std::string> order;  ///< every handler call, in order
};

class ArgParserTest : public ::testing::Test {
 protected:
  ArgParserTest() : dut_("usage: prog [--out DIR] [--count N] FILE...", "Does a thing.") {
    dut_.option("--out", "DIR", "where it goes", p_.out)
        .option("--count", "N", "how many", p_.count)
        .option("--rate", "HZ", "how often", p_.rate)
        .flag("--quiet", "say less", p_.quiet)
        .repeated("--set", "key=value", "an override", p_.sets)
        .option("--domain", "N", "a domain, as an override",
                [this](const std::string& v) { p_.sets.push_back("dds.domain=" + std::to_string(to_int(v))); })
        .positionals("FILE", "the inputs", p_.files, 1, 2);
  }
  bool parse(const std::vector<std::string>& args) { return dut_.parse(args); }
  std::string error_of(const std::vector<std::string>& args) {
    try {
      parse(args);
    } catch (const UsageError& e) {
      return e.what();
    }
    return "";
  }
  Parsed p_;
  ArgParser dut_;
};

TEST_F(ArgParserTest, ValuesFlagsAndPositionalsLandWhereTheyBelong) {
  ASSERT_TRUE(parse({"a.txt", "--out", "/tmp/x", "--count", "-3", "--quiet", "--rate", "2.5e1", "b.txt"}));
  EXPECT_EQ(p_.out, "/tmp/x");
  EXPECT_EQ(p_.count, -3) << "a value is the next argument even if it starts with '-'";
  EXPECT_EQ(p_.rate, 25.0);
  EXPECT_TRUE(p_.quiet);
  EXPECT_EQ(p_.files, (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST_F(ArgParserTest, DefaultsStayWhenAFlagIsNotGiven) {
  ASSERT_TRUE(parse({"a.txt"}));
  EXPECT_EQ(p_.out, "default");
  EXPECT_EQ(p_.count, 1);
  EXPECT_FALSE(p_.quiet);
}

TEST_F(ArgParserTest, RepeatedFlagsAndFlagsFeedingOneListKeepTheirOrder) {
  ASSERT_TRUE(parse({"--set", "a=1", "--domain", "7", "--set", "b=2", "f"}));
  EXPECT_EQ(p_.sets, (std::vector<std::string>{"a=1", "dds.domain=7", "b=2"}));
}

TEST_F(ArgParserTest, ALaterValueReplacesAnEarlierOne) {
  ASSERT_TRUE(parse({"--out", "a", "--out", "b", "f"}));
  EXPECT_EQ(p_.out, "b");
}

TEST_F(ArgParserTest, AnUnknownFlagIsNamedWithWhatIsAllowed) {
  const std::string e = error_of({"--outt", "x", "f"});
  EXPECT_NE(e.find("unknown option '--outt'"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: --out, --count, --rate, --quiet, --set, --domain, --help"), std::string::npos) << e;
  EXPECT_NE(e.find("\nusage: prog"), std::string::npos) << "the synopsis follows: " << e;
}

TEST_F(ArgParserTest, AMissingValueNamesTheFlagAndWhatItTakes) {
  EXPECT_EQ(error_of({"f", "--out"}), "--out needs a value (DIR)\nusage: prog [--out DIR] [--count N] FILE...");
}

TEST_F(ArgParserTest, ABadValueNamesTheFlagAndTheValue) {
  EXPECT_NE(error_of({"f", "--count", "3x"}).find("--count: '3x' is not a whole number"), std::string::npos);
  EXPECT_NE(error_of({"f", "--count", "99999999999"}).find("--count: '99999999999' is not a whole number"),
            std::string::npos);
  EXPECT_NE(error_of({"f", "--rate", "fast"}).find("--rate: 'fast' is not a number"), std::string::npos);
  EXPECT_NE(error_of({"f", "--domain", ""}).find("--domain: '' is not a whole number"), std::string::npos);
}

TEST_F(ArgParserTest, TooFewOrTooManyPositionalsAreRefused) {
  EXPECT_NE(error_of({}).find("expected at least 1 argument (FILE), got 0"), std::string::npos) << error_of({});
  EXPECT_NE(error_of({"a", "b", "c"}).find("unexpected argument 'c' (at most 2: FILE)"), std::string::npos);
}

TEST(ArgParser, WithoutPositionalsAnyArgumentIsRefused) {
  bool q = false;
  ArgParser dut("usage: prog [--quiet]");
  dut.flag("--quiet", "say less", q);
  try {
    dut.parse({"stray"});
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("unexpected argument 'stray'"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dut.parse({"--quiet"}));
  EXPECT_TRUE(q);
}

TEST(ArgParser, ExactlyNPositionalsAndHiddenOnes) {
  std::vector<std::string> words;
  ArgParser exact("usage: prog check PROFILE");
  exact.positionals("check PROFILE", "the command and the profile", words, 2, 2);
  try {
    exact.parse({"check"});
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "expected 2 arguments (check PROFILE), got 1\nusage: prog check PROFILE");
  }
  ArgParser hidden("usage: prog");
  hidden.positionals("ARG", "", words);
  EXPECT_EQ(hidden.usage().find("arguments:"), std::string::npos) << "no help, no arguments section";
  EXPECT_TRUE(hidden.parse({"x", "y"}));
}

TEST(ArgParser, AUsageErrorIsAnInvalidArgument) {
  ArgParser dut("usage: prog");
  EXPECT_THROW(dut.parse({"-x"}), std::invalid_argument);
}

TEST_F(ArgParserTest, HelpPrintsTheUsageAndStopsParsing) {
  ::testing::internal::CaptureStdout();
  EXPECT_FALSE(parse({"--out", "x", "--help", "--bogus"}));
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, dut_.usage() + "\n");
  ::testing::internal::CaptureStdout();
  EXPECT_FALSE(parse({"-h"}));
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), dut_.usage() + "\n");
}

TEST_F(ArgParserTest, TheUsageListsEveryFlagWithItsHelp) {
  EXPECT_EQ(dut_.usage(),
            "usage: prog [--out DIR] [--count N] FILE...\n"
            "Does a thing.\n"
            "arguments:\n"
            "  FILE                 the inputs\n"
            "options:\n"
            "  --out DIR            where it goes\n"
            "  --count N            how many\n"
            "  --rate HZ            how often\n"
            "  --quiet              say less\n"
            "  --set key=value ...  an override\n"
            "  --domain N           a domain, as an override\n"
            "  -h, --help           print this text and exit");
}

TEST(ArgParser, ARegistrationMistakeIsAProgrammingError) {
  bool b = false;
  ArgParser dut("usage: prog");
  dut.flag("--x", "", b);
  EXPECT_THROW(dut.flag("--x", "", b), std::logic_error);
  EXPECT_THROW(dut.flag("--help", "", b), std::logic_error);
  EXPECT_THROW(dut.flag("x", "", b), std::logic_error);
}

TEST(Conversions, QuoteTheTextAndSayWhatIsAllowed) {
  EXPECT_EQ(to_int("42"), 42);
  EXPECT_EQ(to_int("-7"), -7);
  EXPECT_EQ(to_unsigned("18446744073709551615"), 18446744073709551615ull);
  EXPECT_EQ(to_double("0.25"), 0.25);
  auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([] { to_unsigned("-1"); }), "'-1' is not a whole number >= 0");
  EXPECT_EQ(message([] { to_unsigned("18446744073709551616"); }), "'18446744073709551616' is not a whole number >= 0");
  EXPECT_EQ(message([] { to_int("1.5"); }), "'1.5' is not a whole number");
  EXPECT_EQ(message([] { to_double("inf"); }), "'inf' is not a number");
  EXPECT_EQ(message([] { to_double("1e999"); }), "'1e999' is not a number");
  EXPECT_EQ(to_number_in("0.5", 0, 0.5), 0.5);
  EXPECT_EQ(message([] { to_number_in("0.9", 0, 0.5); }), "'0.9' is not a number in [0, 0.5]");
  EXPECT_EQ(message([] { to_number_in("nan", 0, 2147483647); }), "'nan' is not a number in [0, 2.14748e+09]");
}

TEST(Conversions, SplitListDropsEmptyParts) {
  EXPECT_EQ(split_list("robot_1,,robot_2,"), (std::vector<std::string>{"robot_1", "robot_2"}));
  EXPECT_TRUE(split_list("").empty());
  EXPECT_EQ(split_list("a;b", ';'), (std::vector<std::string>{"a", "b"}));
}

}  // namespace
}  // namespace usar::cli
