#include "core/nearest_name.h"

#include <array>
#include <string>

#include <gtest/gtest.h>

namespace brume::core {
namespace {

TEST(NearestName, EditDistanceCountsSingleCharacterEdits) {
    EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // the textbook pair
    EXPECT_EQ(edit_distance("", "abc"), 3u);
    EXPECT_EQ(edit_distance("radius", "radius"), 0u);
    EXPECT_EQ(edit_distance("radiuss", "radius"), 1u);
}

TEST(NearestName, SuggestsOnlyWithinTwoEdits) {
    const std::array<std::string_view, 3> keys{"radius", "center", "rounding"};
    EXPECT_EQ(nearest_name("radus", keys), "radius");
    EXPECT_EQ(nearest_name("centre", keys), "center");  // two substitutions
    EXPECT_FALSE(nearest_name("falloff", keys).has_value());
    // The first of equals: "abx" is one edit from both.
    const std::array<std::string_view, 2> tied{"abc", "abd"};
    EXPECT_EQ(nearest_name("abx", tied), "abc");
    // Words over 64 characters are never typos of a key.
    EXPECT_FALSE(nearest_name(std::string(65, 'r'), keys).has_value());
}

}  // namespace
}  // namespace brume::core
