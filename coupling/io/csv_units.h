// The units line of every CSV file the programs write (history.csv of rve and
// of the Python examples, curve.csv of fe2, particles/points.csv): the line
// after the header is
//
//   # units: U1,U2,...
//
// with one unit per column, in the header's order: SI symbols ("Pa", "m",
// "s", "J", "1/s", "deg"), "-" for dimensionless numbers, counts, flags and
// indices, "text" for a column of words. It starts with '#', so that readers
// that skip comments see the table unchanged: pandas read_csv(comment="#"),
// numpy genfromtxt(names=True), gnuplot; Python's csv module needs the line
// dropped (as examples/plot/plot_rve.py does). The one table of units is
// here (csv_unit); docs/rve.md and docs/fe2.md describe the columns.
#pragma once

#include <map>
#include <string>

namespace coupling
{
/// The prefix of the units line.
inline constexpr const char *csv_units_prefix = "# units: ";

/// The unit of a column of the project's CSV files, "?" for a name it does
/// not know (tests/unit/csv_units.cc: no written column is unknown).
std::string csv_unit(const std::string &column);

/// The units line (with its newline) of a header line (with or without its
/// newline): one unit per comma-separated column; `overrides` replaces the
/// unit of the columns it names (e.g. reaction: "N" in 3D). A unit holds no
/// comma.
std::string csv_units_line(const std::string &header,
                           const std::map<std::string, std::string> &overrides = {});

/// `csv` (a header line, then rows) with the units line after its header,
/// unchanged when it already has one or has no complete header line.
std::string with_units_line(const std::string &csv,
                            const std::map<std::string, std::string> &overrides = {});
} // namespace coupling
