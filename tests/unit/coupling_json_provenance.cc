// summary.json numbers and provenance (coupling/app/json.h, provenance.h).
// Checks: a NaN or an infinity is written as null (fe2 wrote "nan", which is
// not JSON); a number keeps the 10 significant digits the hand-written files
// printed ("%.10g"), and is an integer exactly when that text is one (so a
// reader sees the same values and types as before); the file text is the
// members in the order added; provenance() holds every documented key, a
// UTC ISO 8601 start and non-negative times, and the rank count of its
// communicator; shell_quoted() quotes what a shell would split or expand.
#include "coupling/app/json.h"
#include "coupling/app/provenance.h"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <mpi.h>
#include <regex>

namespace
{
using coupling::Json;
using coupling::json_number;

TEST(Json, NonFiniteIsNull)
{
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(json_number(std::nan("")).is_null());
  EXPECT_TRUE(json_number(inf).is_null());
  EXPECT_TRUE(json_number(-inf).is_null());
  Json j;
  j["a"] = json_number(std::nan(""));
  j["b"] = std::nan(""); // a raw double too (nlohmann writes null)
  j["c"] = 1.5;
  EXPECT_EQ(coupling::json_text(j),
            "{\n  \"a\": null,\n  \"b\": null,\n  \"c\": 1.5\n}\n");
}

TEST(Json, TenDigitsAndIntegers)
{
  EXPECT_TRUE(json_number(12.0).is_number_integer());
  EXPECT_EQ(json_number(12.0).get<long long>(), 12);
  EXPECT_TRUE(json_number(-0.0).is_number_integer()); // "%.10g": "-0"
  EXPECT_TRUE(json_number(1e20).is_number_float());   // "1e+20"
  EXPECT_TRUE(json_number(0.5).is_number_float());
  EXPECT_EQ(json_number(0.123456789012345).get<double>(), 0.1234567890);
  EXPECT_EQ(json_number(2.0 / 3.0).dump(), "0.6666666667");
  EXPECT_EQ(json_number(123456.78901234).dump(), "123456.789");
  EXPECT_EQ(json_number(4.307492127e-07).dump(), "4.307492127e-07");
  EXPECT_EQ(json_number(1.0 / 3.0, 6).dump(), "0.333333");
}

TEST(Json, OrderKept)
{
  Json j;
  j["zeta"]  = 1;
  j["alpha"] = 2;
  EXPECT_EQ(j.dump(), "{\"zeta\":1,\"alpha\":2}");
}

TEST(Provenance, Keys)
{
  const char *argv[] = {"fe2", "a b.prm", "--set", "Output/Directory=it's"};
  coupling::record_run_start(4, argv, "9.9.9", "v9.9.9-1-gabc");
  const Json p = coupling::provenance(MPI_COMM_WORLD);
  for (const char *k : {"version",
                        "git_describe",
                        "command_line",
                        "working_directory",
                        "start_utc",
                        "host",
                        "mpi_ranks",
                        "wall_time_s",
                        "cpu_time_s"})
    EXPECT_TRUE(p.contains(k)) << k;
  EXPECT_EQ(p["version"], "9.9.9");
  EXPECT_EQ(p["git_describe"], "v9.9.9-1-gabc");
  EXPECT_EQ(p["command_line"], "fe2 'a b.prm' --set 'Output/Directory=it'\\''s'");
  EXPECT_TRUE(std::regex_match(p["start_utc"].get<std::string>(),
                               std::regex("20[0-9]{2}-[01][0-9]-[0-3][0-9]T[0-2][0-9]:"
                                          "[0-5][0-9]:[0-6][0-9]Z")));
  int ranks = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  EXPECT_EQ(p["mpi_ranks"], ranks);
  EXPECT_GE(p["wall_time_s"].get<double>(), 0.0);
  EXPECT_GE(p["cpu_time_s"].get<double>(), 0.0);
  EXPECT_FALSE(p["host"].get<std::string>().empty());
}
} // namespace
