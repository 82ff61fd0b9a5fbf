// The error types every room of coupling may throw (no deal.II, no I/O), so
// that io/, point/ and the runs report a user error without including the
// command-line layer (coupling/app/cli.h).
#pragma once

#include <stdexcept>

namespace coupling
{
/// A user error in the input (command line or .prm): the message is complete
/// and meant to be printed as is (the programs exit with status 2).
class InputError : public std::runtime_error
{
 public:
  using std::runtime_error::runtime_error;
};
} // namespace coupling
