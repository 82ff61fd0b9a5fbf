// The names of a choice-valued .prm entry (a Patterns::Selection) and the
// enum it is read into, in one table per entry: parse_choice reads the text
// once, at parameter-parse time; choice_name gives the text back for output
// labels and messages. Header only, no deal.II: every room above macro/ uses
// it (coupling's DEM and bridge entries, the programs' entries).
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace macro
{
/// The allowed values of an entry and what each means, in the order of its
/// Selection pattern, e.g.
///   const Choices<Geometry> geometry_choices = {{"footing", Geometry::footing},
///                                               {"slope", Geometry::slope}};
/// (a namespace-scope Choices keeps its list for the whole program).
template <class E>
using Choices = std::initializer_list<std::pair<const char *, E>>;

/// The allowed values joined by '|', as in the Selection pattern.
template <class E>
std::string choice_names(const Choices<E> choices)
{
  std::string s;
  for (const auto &c : choices)
    s += (s.empty() ? "" : "|") + std::string(c.first);
  return s;
}

/// The value of `value` among `choices`; a value that is none of them (one
/// the entry's Selection pattern did not check) is an std::invalid_argument
/// naming the entry (e.g. "Macro/Geometry"), the value and the allowed ones.
template <class E>
E parse_choice(const std::string &value,
               const Choices<E> choices,
               const std::string &entry)
{
  for (const auto &c : choices)
    if (value == c.first)
      return c.second;
  throw std::invalid_argument(entry + " = '" + value + "' is unknown: allowed " +
                              choice_names(choices));
}

/// The name of `value` in `choices` ("?" when it has none).
template <class E>
const char *choice_name(const E value, const Choices<E> choices)
{
  for (const auto &c : choices)
    if (c.second == value)
      return c.first;
  return "?";
}
} // namespace macro
