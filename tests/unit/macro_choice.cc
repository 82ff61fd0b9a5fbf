// Unit tests of the choice-valued entries (macro/choice.h): parse_choice
// reads a name into its enum and throws on an unknown one, naming the entry,
// the value and the allowed names; choice_name gives the name back; the macro
// entries (Macro/Geometry, Loading/Type, ...) are read into their enums once,
// and their names are those of the .prm.
#include <deal.II/base/parameter_handler.h>
#include <gtest/gtest.h>
#include <macro/choice.h>
#include <macro/parameters.h>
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

// The macro entries: read once into their enums; the names round-trip.
TEST(Choice, MacroEntriesAreReadIntoEnums)
{
  dealii::ParameterHandler prm;
  macro::MacroParameters::declare_parameters(prm);
  macro::LoadingParameters::declare_parameters(prm);
  prm.parse_input_from_string(
      "subsection Macro\n set Geometry = slope\n set Linear solver = gmres\n"
      " set Solution strategy = impl-ex\n set Quadrature = reduced\nend\n"
      "subsection Loading\n set Type = suction change\n set Suction distribution = "
      "hydrostatic\n set Suction change = water table\nend\n");
  macro::MacroParameters m;
  m.parse_parameters(prm);
  macro::LoadingParameters ld;
  ld.parse_parameters(prm);
  EXPECT_EQ(m.geometry, macro::Geometry::slope);
  EXPECT_EQ(m.linear_solver, macro::LinearSolver::gmres);
  EXPECT_EQ(m.solution_strategy, macro::SolutionStrategy::impl_ex);
  EXPECT_TRUE(m.reduced_integration);
  EXPECT_EQ(ld.type, macro::LoadingType::suction_change);
  EXPECT_EQ(ld.suction_distribution, macro::SuctionDistribution::hydrostatic);
  EXPECT_EQ(ld.suction_change, macro::SuctionChange::water_table);
  EXPECT_EQ(ld.suction_path, macro::SuctionPath::linear);
  EXPECT_EQ(macro::to_string(m.geometry), "slope");
  EXPECT_EQ(macro::to_string(ld.type), "suction change");
  EXPECT_EQ(macro::to_string(ld.suction_change), "water table");
  EXPECT_EQ(macro::to_string(macro::LoadingType::strength_reduction),
            "strength reduction");
  EXPECT_EQ(macro::to_string(macro::Geometry::footing), "footing");
}
