// The Table 2 step the coffee_task node reports (ros/coffee_task_node.h: CoffeeStep).

#include <gtest/gtest.h>

#include "stand_in_line/ros/coffee_task_node.h"

namespace stand_in_line_ros {
namespace {

using stand_in_line::behavior::CoffeeState;
using stand_in_line::behavior::LineState;

TEST(CoffeeStep, FollowsTable2) {
  EXPECT_EQ(CoffeeStep(CoffeeState::kWaitForOrder, std::nullopt), 1);
  EXPECT_EQ(CoffeeStep(CoffeeState::kNavigateToCounter, std::nullopt), 2);
  // 3 recognize the people in line, 4 join it, 5 move up in it.
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kApproach), 3);
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kLook), 3);
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kMoveDownLine), 3);
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kEnterLine), 4);
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kTakeHead), 4);
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kInLine), 5);
  EXPECT_EQ(CoffeeStep(CoffeeState::kStandInLine, LineState::kAskInLine), 5);
  EXPECT_EQ(CoffeeStep(CoffeeState::kPlaceOrder, std::nullopt), 6);
  EXPECT_EQ(CoffeeStep(CoffeeState::kWaitForCup, std::nullopt), 7);
  EXPECT_EQ(CoffeeStep(CoffeeState::kNavigateBack, std::nullopt), 8);
  EXPECT_EQ(CoffeeStep(CoffeeState::kAnnounce, std::nullopt), 8);
  EXPECT_EQ(CoffeeStep(CoffeeState::kFailed, std::nullopt), 0);
}

}  // namespace
}  // namespace stand_in_line_ros
