// The progress line every long run prints (common/core/progress.h): its clock text, the time
// left at the pace so far, and where the line goes: in place on a terminal, otherwise a plain
// line at most every N seconds, or when forced.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "common/core/progress.h"

namespace usar::progress {
namespace {

// What a Printer wrote, through a temporary file.
class PrinterTest : public ::testing::Test {
 protected:
  std::FILE* out_ = std::tmpfile();
  std::string written() {
    std::fflush(out_);
    std::rewind(out_);
    std::string s;
    for (int c; (c = std::fgetc(out_)) != EOF;) s += static_cast<char>(c);
    return s;
  }
  void TearDown() override { std::fclose(out_); }
};

TEST(ProgressTest, ClockTextIsMinutesAndRoundedSecondsNeverNegative) {
  EXPECT_EQ(clock_text(0), "0:00");
  EXPECT_EQ(clock_text(5.4), "0:05");
  EXPECT_EQ(clock_text(59.6), "1:00");
  EXPECT_EQ(clock_text(72), "1:12");
  EXPECT_EQ(clock_text(3725), "62:05");
  EXPECT_EQ(clock_text(-3), "0:00");
}

TEST(ProgressTest, SecondsLeftAtTheMeanPaceUnknownBeforeTheFirstStep) {
  EXPECT_FALSE(seconds_left(0, 20, 5).has_value());
  EXPECT_DOUBLE_EQ(*seconds_left(5, 20, 60), 180.0);
  EXPECT_DOUBLE_EQ(*seconds_left(20, 20, 60), 0.0);
  EXPECT_DOUBLE_EQ(*seconds_left(25, 20, 60), 0.0) << "never negative";
  EXPECT_EQ(eta_text(seconds_left(5, 20, 60)), "ETA 3:00");
  EXPECT_EQ(eta_text(std::nullopt), "ETA ?");
}

TEST_F(PrinterTest, OffATerminalAPlainLineAtMostEveryPeriodOrWhenForced) {
  Printer dut_(out_, false, 10);
  dut_.show("a", 0);
  dut_.show("b", 4);
  dut_.show("c", 10);
  dut_.show("d", 12, true);
  dut_.show("e", 13);
  dut_.finish();
  EXPECT_EQ(written(), "a\nc\nd\n");
}

TEST_F(PrinterTest, OnATerminalEveryLineInPlaceEndedByFinish) {
  Printer dut_(out_, true, 10);
  dut_.show("a", 0);
  dut_.show("b", 1);
  dut_.finish();
  dut_.finish();  // once
  EXPECT_EQ(written(), "\ra\033[K\rb\033[K\n");
}

}  // namespace
}  // namespace usar::progress
