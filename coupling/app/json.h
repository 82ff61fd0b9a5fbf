// JSON output of the executables (summary.json, calibration.json) with
// nlohmann-json: members keep the order they are added in, a NaN or an
// infinity is written as null, and a number keeps the 10 significant digits
// the hand-written files had (docs/rve.md, docs/fe2.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace coupling
{
/// A JSON value whose object members keep their insertion order.
using Json = nlohmann::ordered_json;

/// `v` rounded to `digits` significant digits (printf "%.*g"): an integer when
/// that text is one (as "12" was read before), else a double; null when `v`
/// is NaN or infinite.
Json json_number(double v, int digits = 10);

/// `j` as the text of a file: indented by 2, a final newline; invalid UTF-8
/// in strings is replaced (never a throw).
std::string json_text(const Json &j);
} // namespace coupling
