#include "sim/model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sslrl::sim {
namespace {

TEST(FieldPreset, PresetsMatchTheRules) {
  const FieldParams b = field_preset(FieldPreset::div_b);
  EXPECT_DOUBLE_EQ(b.length, 9.0);
  EXPECT_DOUBLE_EQ(b.width, 6.0);
  EXPECT_DOUBLE_EQ(b.goal_width, 1.0);
  EXPECT_DOUBLE_EQ(b.defense_area_width, 2.0);
  const FieldParams a = field_preset(FieldPreset::div_a);
  EXPECT_DOUBLE_EQ(a.length, 12.0);
  EXPECT_DOUBLE_EQ(a.width, 9.0);
  EXPECT_DOUBLE_EQ(a.goal_width, 1.8);
  EXPECT_DOUBLE_EQ(a.defense_area_depth, 1.8);
  const FieldParams t = field_preset(FieldPreset::thesis);
  EXPECT_DOUBLE_EQ(t.length, 6.05);
  EXPECT_DOUBLE_EQ(t.width, 4.05);
}

TEST(FieldPreset, NamesRoundTrip) {
  for (FieldPreset p : {FieldPreset::thesis, FieldPreset::div_b, FieldPreset::div_a}) {
    EXPECT_EQ(parse_field_preset(to_string(p)), p);
  }
  EXPECT_FALSE(parse_field_preset("div_c").has_value());
}

TEST(MakeModel, GoalInnerFacesAreGoalWidthApart) {
  const Model m = make_model(FieldPreset::div_b);
  ASSERT_EQ(m.num_segments, 6);
  const Segment& side = m.segments[0];  // +x goal, +y side wall
  EXPECT_NEAR(side.a.y - side.half_thickness, 0.5 * m.field.goal_width, 1e-12);
  EXPECT_NEAR(side.a.x - side.half_thickness, 0.5 * m.field.length, 1e-12);
  const Segment& back = m.segments[2];
  EXPECT_NEAR(back.a.x - back.half_thickness, 0.5 * m.field.length + m.field.goal_depth, 1e-12);
  EXPECT_NEAR(m.front_half_width, std::sqrt(0.09 * 0.09 - 0.075 * 0.075), 1e-12);
  EXPECT_DOUBLE_EQ(m.wall_max.x, 4.5 + 0.3);
}

TEST(Validate, DefaultsAreValid) { EXPECT_EQ(validate(ModelParams{}), ""); }

TEST(Validate, OutOfRangeNamesTheParameterAndRange) {
  ModelParams p;
  p.kicker.max_kick_speed = 8.0;
  const std::string e = validate(p);
  EXPECT_NE(e.find("kicker.max_kick_speed"), std::string::npos) << e;
  EXPECT_NE(e.find("6.5"), std::string::npos) << e;
  ModelParams q;
  q.ball.rolling_deceleration = std::nan("");
  EXPECT_NE(validate(q).find("ball.rolling_deceleration"), std::string::npos);
  ModelParams r;
  r.timing.substeps = 0;
  EXPECT_NE(validate(r).find("timing.substeps"), std::string::npos);
}

}  // namespace
}  // namespace sslrl::sim
