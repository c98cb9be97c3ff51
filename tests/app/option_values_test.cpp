#include "app/option_values.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace sslrl::app {
namespace {

template <class F>
std::string error_of(F&& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(OptionValues, RobotWithoutVelocityStandsStill) {
  const SceneRobot r = parse_robot_option("yellow,3,1.5,-2,3.14");
  EXPECT_EQ(r.team, sim::Team::yellow);
  EXPECT_EQ(r.id, 3);
  EXPECT_EQ(r.pos, (sim::Vec2{1.5, -2.0}));
  EXPECT_DOUBLE_EQ(r.heading, 3.14);
  EXPECT_EQ(r.vel, (sim::Vec2{}));
  EXPECT_EQ(r.origin.name("pos"), "--robot yellow,3,1.5,-2,3.14 (pos)");
}

TEST(OptionValues, RobotTakesVelocityAndSpaces) {
  const SceneRobot r = parse_robot_option("blue, 0, 0, 0, 0, +0.5, -1e-1");
  EXPECT_EQ(r.vel, (sim::Vec2{0.5, -0.1}));
}

TEST(OptionValues, RobotWithWrongCountShowsTheForm) {
  const std::string e = error_of([] { parse_robot_option("blue,0,1,2"); });
  EXPECT_NE(e.find("--robot blue,0,1,2"), std::string::npos) << e;
  EXPECT_NE(e.find("got 4 values"), std::string::npos) << e;
  EXPECT_NE(e.find("TEAM,ID,X,Y,HEADING[,VX,VY]"), std::string::npos) << e;
}

TEST(OptionValues, RobotFieldsAreChecked) {
  EXPECT_NE(error_of([] { parse_robot_option("red,0,0,0,0"); }).find("blue, yellow"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_robot_option("blue,16,0,0,0"); }).find("allowed 0 to 15"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_robot_option("blue,-1,0,0,0"); }).find("ID '-1'"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_robot_option("blue,0,1x,0,0"); }).find("X '1x' is not a number"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { parse_robot_option("blue,0,0,nan,0"); }).find("Y must be a finite number"),
      std::string::npos);
  EXPECT_NE(error_of([] { parse_robot_option("blue,0,0,0,inf"); }).find("HEADING must be a finite"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_robot_option("blue,0,,0,0"); }).find("X '' is not a number"),
            std::string::npos);
}

TEST(OptionValues, CommandDefaultsToFieldFrameAndNoKick) {
  const CommandOption c = parse_command_option("blue,1,0.5,1.5,1,-1,2");
  EXPECT_EQ(c.team, sim::Team::blue);
  EXPECT_EQ(c.id, 1);
  EXPECT_DOUBLE_EQ(c.command.from, 0.5);
  EXPECT_DOUBLE_EQ(c.command.until, 1.5);
  EXPECT_EQ(c.command.command.velocity, (sim::Vec2{1.0, -1.0}));
  EXPECT_DOUBLE_EQ(c.command.command.omega, 2.0);
  EXPECT_EQ(c.command.command.frame, sim::VelocityFrame::field);
  EXPECT_EQ(c.command.command.kick, sim::KickMode::none);
  EXPECT_DOUBLE_EQ(c.command.command.kick_speed, 0.0);
}

TEST(OptionValues, CommandTakesFrameKickAndSpeed) {
  const CommandOption c = parse_command_option("yellow,2,0,1,1,0,0,robot,now,4.5");
  EXPECT_EQ(c.command.command.frame, sim::VelocityFrame::robot);
  EXPECT_EQ(c.command.command.kick, sim::KickMode::kick_now);
  EXPECT_DOUBLE_EQ(c.command.command.kick_speed, 4.5);
}

TEST(OptionValues, CommandFieldsAreChecked) {
  EXPECT_NE(error_of([] { parse_command_option("blue,0,0,1,0,0"); }).find("need 7 to 10"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_command_option("blue,0,0,1,0,0,0,world"); }).find("field, robot"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { parse_command_option("blue,0,0,1,0,0,0,field,hard"); }).find("none, auto, now"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              parse_command_option("blue,0,0,1,0,0,0,field,auto,fast");
            }).find("KICK_SPEED 'fast'"),
            std::string::npos);
}

TEST(OptionValues, Vec2NeedsTwoNumbers) {
  EXPECT_EQ(parse_vec2_option("--ball", "1,-2.5"), (sim::Vec2{1.0, -2.5}));
  const std::string e = error_of([] { parse_vec2_option("--ball", "1"); });
  EXPECT_NE(e.find("--ball 1: got 1 values; expected X,Y"), std::string::npos) << e;
}

TEST(OptionValues, UnsignedCheckRefusesSignsAndRange) {
  constexpr auto kMax = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(check_unsigned("18446744073709551615", 0, kMax), "");
  EXPECT_NE(check_unsigned("18446744073709551616", 0, kMax), "");
  EXPECT_NE(check_unsigned("-1", 0, kMax), "");
  EXPECT_EQ(check_unsigned("0", 1, 10), "'0' is not an integer in [1, 10]");
  EXPECT_EQ(check_unsigned("11", 1, 10, "control steps"),
            "'11' is not an integer in [1, 10] control steps");
  EXPECT_NE(check_unsigned("1.0", 1, 10), "");
}

TEST(OptionValues, NumberCheckRefusesRangeAndNaN) {
  EXPECT_EQ(check_number("0.5", 0.001, 3600), "");
  EXPECT_NE(check_number("0", 0.001, 3600), "");
  EXPECT_NE(check_number("nan", 0.001, 3600), "");
  EXPECT_NE(check_number("1s", 0.001, 3600), "");
}

}  // namespace
}  // namespace sslrl::app
