#include "railval/acquisition/channel_names.hpp"

#include <gtest/gtest.h>

namespace railval::acquisition {
namespace {

// Tests the W<n>.<L|R>.<quantity>[.<group>] grammar on valid and invalid names.
TEST(ChannelNames, ParsesWheelChannelsAndRejectsOthers) {
  const auto channel = parse_wheel_channel("W12.R.eps_P.g2");
  ASSERT_TRUE(channel.has_value());
  EXPECT_EQ(channel->wheelset, 12);
  EXPECT_EQ(channel->side, 'R');
  EXPECT_EQ(channel->quantity, "eps_P");
  EXPECT_EQ(channel->group, "g2");
  for (const char* bad :
       {"W0.L.P_kN", "W1.X.P_kN", "W.L.P_kN", "W1.L.", "X1.L.P_kN", "W1.L.eps_P."}) {
    EXPECT_FALSE(parse_wheel_channel(bad).has_value()) << bad;
  }
  EXPECT_EQ(wheel_channel_name(3, 'L', "eps_Q", "g1"), "W3.L.eps_Q.g1");
  EXPECT_EQ(wheel_id(2, 'R'), "W2.R");
}

// Tests the unit implied by each kind of name (docs/formats.md).
TEST(ChannelNames, ImpliesUnitsFromNames) {
  EXPECT_EQ(unit_for_channel("time_s", "ue"), "s");
  EXPECT_EQ(unit_for_channel("W1.L.eps_P", "mV/V"), "mV/V");
  EXPECT_EQ(unit_for_channel("W1.L.P_kN", "ue"), "kN");
  EXPECT_EQ(unit_for_channel("CB2.acc_z", "ue"), "m/s^2");
  EXPECT_EQ(unit_for_channel("speed_kmh", "ue"), "km/h");
  EXPECT_EQ(unit_for_channel("W1.angle_deg", "ue"), "deg");
  EXPECT_EQ(unit_for_channel("custom", "ue"), "");
  EXPECT_TRUE(is_strain_channel("W1.R.eps_Q"));
  EXPECT_FALSE(is_strain_channel("W1.R.Q_kN"));
  EXPECT_TRUE(is_strain_unit("ue"));
  EXPECT_FALSE(is_strain_unit("kN"));
}

}  // namespace
}  // namespace railval::acquisition
