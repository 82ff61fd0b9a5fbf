// HDF5 cache of bridge tables (coupling/io/bridge_table_io.h): a written table
// reads back bit for bit; the cache builds once and then reads; no temporary
// file is left; a file that is not a table is an error naming the file.
#include "coupling/io/bridge_table_io.h"

#include "coupling/app/cli.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

using micro::capillary::BridgeTable;
using micro::capillary::BridgeTableSpec;

namespace
{
BridgeTableSpec small_spec()
{
  BridgeTableSpec s;
  s.theta            = 0.2;
  s.ratio_max        = 2;
  s.sstar_min        = 1;
  s.sstar_max        = 100;
  s.n_ratio          = 4;
  s.sstar_per_decade = 2;
  s.n_gap            = 8;
  s.rupture_refine   = 2;
  return s;
}

std::filesystem::path scratch()
{
  auto d = std::filesystem::temp_directory_path() /
           ("unsat_bridge_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}
} // namespace

TEST(BridgeTableIo, RoundTripAndCache)
{
  const auto dir = scratch();
  bool built     = false;
  const auto a   = coupling::cached_bridge_table(dir.string(), small_spec(), &built);
  EXPECT_TRUE(built);
  const auto file = dir / coupling::bridge_table_file_name(small_spec());
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto b = coupling::cached_bridge_table(dir.string(), small_spec(), &built);
  EXPECT_FALSE(built);
  EXPECT_EQ(a.rupture_data(), b.rupture_data());
  EXPECT_EQ(a.force_data(), b.force_data());
  EXPECT_EQ(a.field_data(), b.field_data());
  EXPECT_EQ(a.force(1.3, 7.0, 0.01), b.force(1.3, 7.0, 0.01));
  int files = 0;
  for (const auto &e : std::filesystem::directory_iterator(dir))
  {
    ++files;
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 1);
  // A different resolution is a different file.
  auto s  = small_spec();
  s.n_gap = 9;
  EXPECT_NE(coupling::bridge_table_file_name(s),
            coupling::bridge_table_file_name(small_spec()));
  std::filesystem::remove_all(dir);
}

TEST(BridgeTableIo, BadFilesAreErrors)
{
  const auto dir  = scratch();
  const auto junk = (dir / "junk.h5").string();
  std::ofstream(junk) << "not hdf5";
  try
  {
    coupling::read_bridge_table(junk);
    ADD_FAILURE() << "read a junk file";
  }
  catch (const std::runtime_error &e)
  {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
  EXPECT_THROW(coupling::read_bridge_table((dir / "missing.h5").string()),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

// A file with the right format tag but inconsistent data (a /force dataset
// with fewer values than its /spec implies) is an error naming the file, not
// a crash or a table built from garbage.
TEST(BridgeTableIo, InconsistentTableIsAnError)
{
  const auto dir  = scratch();
  const auto good = coupling::cached_bridge_table(dir.string(), small_spec());
  const auto file = (dir / coupling::bridge_table_file_name(small_spec())).string();
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "force", H5P_DEFAULT), 0);
    const std::vector<double> few(3, 1.0);
    const hsize_t n   = few.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set   = H5Dcreate2(
        f, "force", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, few.data()),
              0);
    H5Dclose(set);
    H5Sclose(space);
    H5Fclose(f);
  }
  try
  {
    coupling::read_bridge_table(file);
    ADD_FAILURE() << "read an inconsistent table";
  }
  catch (const std::runtime_error &e)
  {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// The .prm subsection: defaults parse, a scene inside the table gets valid
// parameters, a scene outside it is an InputError naming the entry.
TEST(BridgeTableIo, PrmSubsectionAndCoverage)
{
  dealii::ParameterHandler prm;
  coupling::declare_bridge_parameters(prm);
  prm.parse_input_from_string("subsection Capillary bridges\n"
                              "  set Enabled = true\n"
                              "  set Suction = 20e3\n"
                              "  set Contact angle = 0\n"
                              "  set Table ratio nodes = 4\n"
                              "  set Table s* nodes per decade = 2\n"
                              "  set Table gap nodes = 8\n"
                              "end\n");
  auto b = coupling::parse_bridge_parameters(prm);
  EXPECT_TRUE(b.enabled);
  EXPECT_EQ(b.model, micro::capillary::BridgeModel::table);
  const auto p = coupling::make_pendular_params(b, 0.4e-3, 0.8e-3);
  ASSERT_TRUE(p.table);
  EXPECT_EQ(p.table->spec().n_gap, 8);
  auto expect_input_error = [](auto &&f, const std::string &word)
  {
    try
    {
      f();
      ADD_FAILURE() << "accepted";
    }
    catch (const coupling::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_input_error([&] { coupling::make_pendular_params(b, 0.1e-3, 0.8e-3); },
                     "Table largest radius ratio");
  b.suction = 2e6; // s* = 2e6 * 0.8e-3 / 0.0728 = 2.2e4 > 1e4
  expect_input_error([&] { coupling::make_pendular_params(b, 0.4e-3, 0.8e-3); },
                     "Table largest s*");
  b.suction = 0;
  expect_input_error([&] { coupling::make_pendular_params(b, 0.4e-3, 0.8e-3); },
                     "Suction");
  b.model = micro::capillary::BridgeModel::exact;
  EXPECT_NO_THROW(coupling::make_pendular_params(b, 0.4e-3, 0.8e-3));
}
