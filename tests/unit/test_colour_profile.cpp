#include <fstream>
#include <gtest/gtest.h>

#include "analysis/colour_profile.hpp"
#include "core/assets.hpp"
#include "core/error.hpp"
#include "support/paths.hpp"

using analysis::ColourProfile;

namespace {
std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = testing_support::scratch("profile") / name;
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const std::filesystem::path& p) {
  try {
    ColourProfile::load(p);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ColourProfile, ShippedBpTaedProfileLoads) {
  const auto p = ColourProfile::load(core::asset("profiles/bp-taed.toml"));
  ASSERT_EQ(p.species.size(), 2u);
  EXPECT_EQ(p.species[0].name, "BP");
  EXPECT_EQ(p.species[1].name, "TAED");
  EXPECT_DOUBLE_EQ(p.species[1].diameter_mm, 0.938);
  EXPECT_FALSE(p.background.empty());
}

TEST(ColourProfile, RoundTripsThroughToml) {
  const auto p = ColourProfile::load(core::asset("profiles/bp-taed.toml"));
  const auto q = ColourProfile::load(write("rt.toml", p.to_toml()));
  ASSERT_EQ(q.species.size(), p.species.size());
  EXPECT_EQ(q.species[1].colours, p.species[1].colours);
  EXPECT_EQ(q.background, p.background);
  EXPECT_DOUBLE_EQ(q.rejection_distance, p.rejection_distance);
}

TEST(ColourProfile, UnknownKeyNamesFileLineAndKey) {
  const auto p = write("bad.toml", "name = \"x\"\n[[species]]\nname = \"A\"\ncolour = [1, 2, 3]\ncolor = [1, 2, 3]\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("bad.toml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("species[0].color"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(ColourProfile, BadValuesAreRefused) {
  EXPECT_NE(error_of(write("a.toml", "[[species]]\nname = \"A\"\ncolour = [1, 2, 300]\n")).find("0..255"), std::string::npos);
  EXPECT_NE(error_of(write("b.toml", "[[species]]\nname = \"A\"\n")).find("missing reference colour"), std::string::npos);
  EXPECT_NE(error_of(write("c.toml", "name = \"x\"\n")).find("[[species]]"), std::string::npos);
  EXPECT_NE(error_of(write("d.toml", "[[species]]\nname = \"A\"\ncolour = [1, 2, 3]\ndiameter_mm = -1\n")).find("> 0"),
            std::string::npos);
  EXPECT_NE(error_of(write("e.toml", "[[species]\n")).find("e.toml:1"), std::string::npos);
  EXPECT_NE(error_of("/nonexistent/p.toml").find("no such profile file"), std::string::npos);
  // floats where whole numbers belong, in range or far out of it (a cast of 1e58 is undefined)
  for (const char* c : {"1E58", "-1e300", "2.5", "nan", "inf"})
    EXPECT_NE(error_of(write("f.toml", std::string("[[species]]\nname = \"A\"\ncolour = [1, ") + c + ", 3]\n")).find("0..255"),
              std::string::npos) << c;
  // a whole float is a whole number
  EXPECT_EQ(error_of(write("g.toml", "[[species]]\nname = \"A\"\ncolour = [1.0, 2, 3]\n")), "");
}
