// One vocabulary for the DEM cell (docs/architecture.md, "The cell's
// subsections"): rve spreads the cell's entries over Packing, Material, Cell
// and Control, fe2 keeps them in Micro and Coupling. Whatever the subsection,
// an entry of the cell that both programs declare must have in both the same
// name, pattern (range) and documentation; only its default may differ
// (CellEntryDefaults::rve / fe2).
//
// Quantity: for every entry of the DEM cell, its pattern description and
// documentation as each program's ParameterHandler prints them (XML).
// Reference: the other program's; tolerance: none (the texts are equal).
// The entries of the cell: those of the shared declarations of
// coupling/point/dem_parameters.cc (declare_packing_entries, ...,
// declare_effect_entries), each of which must be in both programs, plus any
// other name the two programs' cell subsections both hold.
//
// With UNSAT_PRINT_CELL_TABLE=1 the test prints the table of docs/architecture.md
// (entry, rve subsection, fe2 subsection, unit, range, default in each).
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <coupling/fe2/run_loop.h>
#include <coupling/point/dem_parameters.h>
#include <coupling/point/scenes.h>
#include <coupling/rve/rve_run.h>
#include <cstdlib>
#include <deal.II/base/parameter_handler.h>
#include <gtest/gtest.h>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

using namespace coupling;

namespace
{
struct Entry
{
  std::string section, value, documentation, pattern;
};

/// deal.II's XML names: [A-Za-z0-9] as they are, any other byte as _XX (hex).
std::string demangle(const std::string &s)
{
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] == '_' && i + 2 < s.size())
    {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    }
    else
      out += s[i];
  return out;
}

/// The entries of the top-level subsections `sections` of prm, by name.
std::map<std::string, Entry> entries(const dealii::ParameterHandler &prm,
                                     const std::set<std::string> &sections)
{
  std::ostringstream xml;
  prm.print_parameters(xml, dealii::ParameterHandler::XML);
  std::istringstream in(xml.str());
  boost::property_tree::ptree tree;
  boost::property_tree::read_xml(in, tree);
  std::map<std::string, Entry> out;
  for (const auto &[key, section] : tree.get_child("ParameterHandler"))
  {
    const std::string name = demangle(key);
    if (sections.count(name) == 0)
      continue;
    for (const auto &[ekey, e] : section)
      if (e.count("value") > 0) // an entry, not a nested subsection
      {
        const std::string n = demangle(ekey);
        EXPECT_EQ(out.count(n), 0u) << n << " is in two cell subsections";
        out[n] = {name,
                  e.get<std::string>("default_value"),
                  e.get<std::string>("documentation"),
                  e.get<std::string>("pattern_description")};
      }
  }
  return out;
}

/// The names the shared declarations of the cell put into a subsection.
std::set<std::string> shared_cell_entries()
{
  dealii::ParameterHandler prm;
  prm.enter_subsection("Cell");
  const CellEntryDefaults d = CellEntryDefaults::rve();
  declare_packing_entries(prm, d);
  declare_contact_entries(prm);
  declare_friction_entries(prm, d);
  declare_density_entries(prm);
  declare_time_step_entries(prm);
  declare_effect_entries(prm);
  prm.leave_subsection();
  std::set<std::string> names;
  for (const auto &[n, e] : entries(prm, {"Cell"}))
    names.insert(n);
  return names;
}

/// The unit of a documentation: its last [...] ("" if none).
std::string unit_of(const std::string &doc)
{
  const auto b = doc.rfind('['), e = doc.rfind(']');
  return b != std::string::npos && e != std::string::npos && e > b
             ? doc.substr(b, e - b + 1)
             : "";
}

struct Programs
{
  std::map<std::string, Entry> rve, fe2;
  Programs()
  {
    dealii::ParameterHandler r, f;
    declare_rve_parameters(r);
    Fe2Parameters::declare_parameters(f);
    rve = entries(r, {"Packing", "Material", "Cell", "Control"});
    fe2 = entries(f, {"Micro", "Coupling"});
  }
};
} // namespace

TEST(CellVocabulary, SharedEntriesAreInBothPrograms)
{
  const Programs p;
  const auto shared = shared_cell_entries();
  EXPECT_GE(shared.size(), 15u); // packing 8, contact 3, friction 2, density 2, ...
  for (const auto &n : shared)
  {
    EXPECT_EQ(p.rve.count(n), 1u) << "rve does not declare the cell entry " << n;
    ASSERT_EQ(p.fe2.count(n), 1u) << "fe2 does not declare the cell entry " << n;
    EXPECT_EQ(p.fe2.at(n).section, "Micro") << n;
  }
}

TEST(CellVocabulary, CommonEntriesHaveOneMeaning)
{
  const Programs p;
  // Known differences, each with its reason; any other is a failure:
  // - Packing source: rve can load a packing file (Packing/File), fe2's cells
  //   are generated (CellEntryDefaults::file_source), by design;
  // - Max strain rate: two meanings under one name (rve Control: the cap of
  //   the servoed rates; fe2 Coupling: the cap of a point's imposed
  //   increments), both [1/s]; open (docs/architecture.md, "Open").
  const std::set<std::string> by_design = {"Packing source", "Max strain rate"};
  unsigned int common                   = 0;
  for (const auto &[n, r] : p.rve)
  {
    const auto it = p.fe2.find(n);
    if (it == p.fe2.end())
      continue;
    ++common;
    const Entry &f = it->second;
    if (by_design.count(n) > 0)
    {
      EXPECT_NE(r.documentation, f.documentation) << n << " is one meaning now: "
                                                  << "drop it from the known differences";
      continue;
    }
    EXPECT_EQ(r.pattern, f.pattern)
        << n << ": rve " << r.section << ", fe2 " << f.section;
    EXPECT_EQ(r.documentation, f.documentation)
        << n << ": rve " << r.section << ", fe2 " << f.section;
  }
  EXPECT_GE(common, shared_cell_entries().size());

  if (std::getenv("UNSAT_PRINT_CELL_TABLE") != nullptr)
  {
    std::cout << "| entry | rve | fe2 | unit | range (rve / fe2) | default rve | "
                 "default fe2 |\n|---|---|---|---|---|---|---|\n";
    for (const auto &[n, r] : p.rve)
      if (p.fe2.count(n) > 0)
      {
        const Entry &f = p.fe2.at(n);
        std::cout << "| " << n << " | " << r.section << " | " << f.section << " | "
                  << unit_of(r.documentation) << " | " << r.pattern
                  << (r.pattern == f.pattern ? "" : " / " + f.pattern) << " | "
                  << (r.value.empty() ? "(empty)" : r.value) << " | "
                  << (f.value.empty() ? "(empty)" : f.value) << " |\n";
      }
  }
}
