// The units line of the CSV files (coupling/io/csv_units.h, docs/design.md
// "Units in every file") and the units attribute of the HDF5 layer
// (coupling/io/hdf5_file.h). Reference: the unit columns of the tables in
// docs/rve.md and docs/fe2.md.
// - every column of the headers the programs write has a known unit (the
//   headers are spelled out here as rve and fe2 write them: a column added to a
//   program without a unit shows up as "?" in regression/units, this test pins
//   the table itself), among them the strength-reduction curve (not run there);
// - with_units_line puts the line after the header, once (a restarted curve
//   keeps one line), and applies the overrides (reaction of a 3D model: N);
// - set_units / units round-trip, replace an existing attribute, and an
//   integer attribute is stored as an integer.
#include "coupling/io/csv_units.h"

#include "coupling/io/hdf5_file.h"

#include <filesystem>
#include <gtest/gtest.h>
#include <sstream>
#include <unistd.h>

namespace
{
std::vector<std::string> split(const std::string &s)
{
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    v.push_back(x);
  return v;
}

std::string units_of(const std::string &header)
{
  std::string l = coupling::csv_units_line(header);
  EXPECT_EQ(l.rfind(coupling::csv_units_prefix, 0), 0u) << l;
  EXPECT_EQ(l.back(), '\n');
  return l.substr(std::string(coupling::csv_units_prefix).size(),
                  l.size() - 1 - std::string(coupling::csv_units_prefix).size());
}
} // namespace

TEST(CsvUnits, EveryWrittenColumnIsKnown)
{
  const std::vector<std::string> headers = {
      // fe2 curve.csv (coupling/fe2/run_loop.cc) with the DEM columns (dem_runs.cc)
      "step,stage,load_factor,gravity_factor,settlement_m,reaction,pressure_Pa,"
      "newton_iterations,newton_at_floor,residual_ratio,cuts,failed_share,new_failed_"
      "share,"
      "max_utilisation,band_to_surface,wall_time_s,max_displacement_m,kinetic_energy_"
      "ratio,"
      "dem_trials,dem_steps,dem_points_run,dem_warnings,dem_s_max,dem_s_mean,imbalance,"
      "particle_steps_per_s,repartitioned_cells,weight_imbalance_before,"
      "weight_imbalance_after,weight_cell_max",
      // strength reduction
      "trial,strength_reduction_factor,stable,steps,newton_iterations,cuts,wall_time_s",
      // particles/points.csv
      "step,series,point,utilisation,spheres,lines,contacts,bridges,measured_contacts,"
      "measured_bridges",
      // rve history.csv, wall box columns
      "step,time,p,q,lode_deg,porosity,coordination,unbalanced,kinetic_energy,"
      "inertial_number,lw_xx,lw_yy,lw_zz,lw_p,lw_q,wall_identity_residual,wall_contacts,"
      "box_x,box_y,box_z,Sr,liquid_fraction,bridges,contact_bridges,distant_bridges,"
      "overlapping_menisci,suction,identity_residual"};
  for (const std::string &h : headers)
  {
    const auto names = split(h), units = split(units_of(h));
    ASSERT_EQ(names.size(), units.size()) << h;
    for (std::size_t k = 0; k < names.size(); ++k)
      EXPECT_NE(units[k], "?") << names[k];
  }
  const char *c = "xyz";
  for (const char *t : {"eps", "sig"})
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_EQ(coupling::csv_unit(std::string(t) + "_" + c[i] + c[j]),
                  std::string(t) == "eps" ? "-" : "Pa");
  for (const char *t : {"sigc", "sigcap", "schi", "B", "M", "clamp", "sigtot", "sigeff"})
    for (const char *k : {"xx", "yy", "zz", "xy", "xz", "yz", "p", "dyx"})
      EXPECT_EQ(coupling::csv_unit(std::string(t) + "_" + k), "Pa") << t << "_" << k;
  // docs/rve.md, docs/fe2.md
  EXPECT_EQ(coupling::csv_unit("time"), "s");
  EXPECT_EQ(coupling::csv_unit("lode_deg"), "deg");
  EXPECT_EQ(coupling::csv_unit("kinetic_energy"), "J");
  EXPECT_EQ(coupling::csv_unit("settlement_m"), "m");
  EXPECT_EQ(coupling::csv_unit("pressure_Pa"), "Pa");
  EXPECT_EQ(coupling::csv_unit("reaction"), "N/m");
  EXPECT_EQ(coupling::csv_unit("stage"), "text");
  EXPECT_EQ(coupling::csv_unit("particle_steps_per_s"), "1/s");
  EXPECT_EQ(coupling::csv_unit("no_such_column"), "?");
}

TEST(CsvUnits, LineAfterTheHeaderOnce)
{
  const std::string csv  = "step,settlement_m,reaction\n1,0.001,5\n2,0.002,6\n";
  const std::string with = coupling::with_units_line(csv, {{"reaction", "N"}});
  EXPECT_EQ(with, "step,settlement_m,reaction\n# units: -,m,N\n1,0.001,5\n2,0.002,6\n");
  EXPECT_EQ(coupling::with_units_line(with), with);
  EXPECT_EQ(coupling::with_units_line("step,time"), "step,time"); // no complete header
  EXPECT_EQ(coupling::with_units_line("step,time\n"), "step,time\n# units: -,s\n");
}

TEST(Hdf5Units, AttributeRoundTripAndIntegers)
{
  namespace fs = std::filesystem;
  const fs::path p =
      fs::temp_directory_path() / ("unsat_units_" + std::to_string(::getpid()) + ".h5");
  {
    auto f = coupling::h5::File::create(p.string(), "units test");
    f.write<double>("x", {1.0, 2.0}, {2});
    f.set_units("x", "m");
    f.set_units("x", "Pa"); // replaced, not an error
    f.set_attribute("count", 7);
    f.commit();
  }
  const auto f = coupling::h5::File::open(p.string(), "units test");
  EXPECT_EQ(f.units("x"), "Pa");
  EXPECT_EQ(f.number_attribute("count"), 7.0);
  const coupling::h5::Handle a(H5Aopen(f.id(), "count", H5P_DEFAULT), H5Aclose);
  const coupling::h5::Handle t(H5Aget_type(a.get()), H5Tclose);
  EXPECT_EQ(H5Tget_class(t.get()), H5T_INTEGER);
  EXPECT_THROW(f.set_units("missing", "m"), coupling::h5::Error);
  fs::remove(p);
}
