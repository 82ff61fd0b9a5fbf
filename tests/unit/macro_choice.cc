// Unit tests of the choice-valued entries (macro/choice.h): parse_choice
// reads a name into its enum and throws on an unknown one, naming the entry,
// the value and the allowed names; choice_name gives the name back.
#include <gtest/gtest.h>
#include <macro/choice.h>
#include <stdexcept>
#include <string>

namespace
{
enum class Colour
{
  red,
  light_blue
};
const macro::Choices<Colour> colours = {{"red", Colour::red},
                                        {"light blue", Colour::light_blue}};
} // namespace

TEST(Choice, ParsesNamesAndGivesThemBack)
{
  EXPECT_EQ(macro::parse_choice("red", colours, "Paint/Colour"), Colour::red);
  EXPECT_EQ(macro::parse_choice("light blue", colours, "Paint/Colour"),
            Colour::light_blue);
  EXPECT_STREQ(macro::choice_name(Colour::light_blue, colours), "light blue");
  EXPECT_EQ(macro::choice_names(colours), "red|light blue");
}

TEST(Choice, UnknownNameNamesEntryValueAndAllowed)
{
  try
  {
    macro::parse_choice("green", colours, "Paint/Colour");
    FAIL() << "no error";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_EQ(std::string(e.what()),
              "Paint/Colour = 'green' is unknown: allowed red|light blue");
  }
}
