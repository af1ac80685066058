// TidyNumberTest.cpp — the rounding and text form of auv_tune's numbers (sim_host/tune/TidyNumber.hpp).
#include "sim_host/tune/TidyNumber.hpp"

#include <gtest/gtest.h>

namespace auv::tune {
namespace {

TEST(TidyNumber, RoundsToSignificantDigits) {
  EXPECT_DOUBLE_EQ(roundSignificant(120.466, 3), 120.0);
  EXPECT_DOUBLE_EQ(roundSignificant(0.016034, 3), 0.016);
  EXPECT_DOUBLE_EQ(roundSignificant(9.996, 3), 10.0);
  EXPECT_DOUBLE_EQ(roundSignificant(-0.8751, 2), -0.88);
  EXPECT_DOUBLE_EQ(roundSignificant(0.0, 3), 0.0);
  // Bit for bit the double a reader parses from the text (0.69 = 0.25 × 2.76 was 1 ulp off before).
  EXPECT_EQ(roundSignificant(0.25 * 2.76, 2), 0.69);
  EXPECT_EQ(roundSignificant(0.0124 * 6023.3, 3), 74.7);
}

TEST(TidyNumber, TextIsDecimalWithAPoint) {
  EXPECT_EQ(tidyText(220.0, 3), "220.0");
  EXPECT_EQ(tidyText(1000.0, 3), "1000.0");
  EXPECT_EQ(tidyText(0.0005, 3), "0.0005");
  EXPECT_EQ(tidyText(96.6, 3), "96.6");
  EXPECT_EQ(tidyText(0.0344, 3), "0.0344");
  EXPECT_EQ(tidyText(1.3, 3), "1.3");
  EXPECT_EQ(tidyText(0.0, 3), "0.0");
  EXPECT_EQ(tidyText(roundSignificant(0.000045113, 3), 3), "0.0000451");
}

}  // namespace
}  // namespace auv::tune
