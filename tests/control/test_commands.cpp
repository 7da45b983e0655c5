// The command vocabulary's event table (control/stack/commands.hpp): every action leaves the
// event of its own row, and the log's word and the plots' label are written from that row.
#include <gtest/gtest.h>

#include <string>

#include "control/stack/commands.hpp"
#include "control/strategies/strategy.hpp"

namespace forcelab::control::act {
namespace {

std::string logText(Event e, std::uint8_t arg, int strategy) {
  std::string s;
  appendLogText(s, e, arg, strategy);
  return s;
}

TEST(Commands, EveryActionLeavesTheEventOfItsRow) {
  EXPECT_EQ(eventOf(Action{Switch{}}), Event::kSwitch);
  EXPECT_EQ(eventOf(Action{Gains{}}), Event::kGains);
  EXPECT_EQ(eventOf(Action{Bidirectional{}}), Event::kSwitching);
  EXPECT_EQ(eventOf(Action{Thresholds{}}), Event::kThresholds);
  EXPECT_EQ(eventOf(Action{ZeroSensor{}}), Event::kZeroSensor);
  EXPECT_EQ(eventOf(Action{SafetyStop{}}), Event::kSafetyStop);
  EXPECT_EQ(eventOf(Action{ClearStop{}}), Event::kClearStop);
  EXPECT_EQ(eventOf(Action{PlantFault{}}), Event::kPlantFault);
  // A plant fault is the scenario's injection: in neither the log nor the plots.
  EXPECT_FALSE(logged(Event::kPlantFault));
  EXPECT_TRUE(markerText(Event::kPlantFault, 0, 0).empty());
  EXPECT_FALSE(logged(Event::kNone));
}

// The log's event column keeps its words ("switch:impact", "gains:Kfi", ...): scripts match on
// them, and the shipped scenarios' logs are byte-identical to before the table.
TEST(Commands, TheLogAndTheMarkerSayWhatTheRowSays) {
  const int impact = strategyIndex("impact"), integral = strategyIndex("integral");
  ASSERT_GE(impact, 0);
  ASSERT_GE(integral, 0);
  const StrategyInfo& in = strategies()[static_cast<std::size_t>(integral)];
  const int kfi = paramIndex(in, "Kfi");
  ASSERT_GE(kfi, 0);
  const auto u8 = [](int v) { return static_cast<std::uint8_t>(v); };
  EXPECT_EQ(logText(Event::kSwitch, u8(impact), integral), "switch:impact");
  EXPECT_EQ(markerText(Event::kSwitch, u8(impact), impact), "-> impact");
  EXPECT_EQ(logText(Event::kGains, u8(kfi), integral), "gains:Kfi");
  EXPECT_EQ(markerText(Event::kGains, u8(kfi), integral), "gains: Kfi");
  EXPECT_EQ(logText(Event::kSwitching, 0, integral), "switching:unidirectional");
  EXPECT_EQ(logText(Event::kSwitching, 1, integral), "switching:bidirectional");
  EXPECT_EQ(logText(Event::kThresholds, 0, integral), "thresholds");
  EXPECT_EQ(logText(Event::kZeroSensor, 0, integral), "zero_sensor");
  EXPECT_EQ(markerText(Event::kZeroSensor, 0, integral), "re-zero");
  EXPECT_EQ(logText(Event::kSafetyStop, u8(static_cast<int>(SafetyReason::kForceLimit)), integral),
            "safety_stop");
  EXPECT_EQ(markerText(Event::kSafetyStop, u8(static_cast<int>(SafetyReason::kForceLimit)), 0),
            "STOP: measured force limit");
  EXPECT_EQ(logText(Event::kClearStop, 0, integral), "clear_stop");
  EXPECT_EQ(logText(Event::kScript, 0, integral), "script");
  // An argument out of range writes the word alone, never past the registry.
  EXPECT_EQ(logText(Event::kSwitch, 250, integral), "switch:");
  EXPECT_EQ(logText(Event::kGains, 250, integral), "gains:");
}

}  // namespace
}  // namespace forcelab::control::act
