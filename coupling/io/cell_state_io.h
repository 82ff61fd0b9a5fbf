// micro::CellState as a flat record of doubles (for MaterialPoint::save/load
// and checkpoints): the layout is in docs/coupling.md §save. Every integer
// (ids, indices, counters, flags) is stored exactly as a double (< 2^53).
// CellState::replications (micro::Cell::replicate) is not stored: a record
// keeps the format it had before; a read state counts replications from 0.
#pragma once

#include <cstddef>
#include <micro/cell.h>
#include <vector>

namespace coupling
{
/// Append `state` to `out` (docs/coupling.md §save, "cell state").
void append_cell_state(const micro::CellState &state, std::vector<double> &out);

/// Read a record written by append_cell_state from data[at ...] and advance
/// `at` past it. Throws std::invalid_argument for a truncated record, a count
/// or flag that is not a whole number in range; the values themselves are
/// validated by micro::Cell::import_state.
micro::CellState read_cell_state(const std::vector<double> &data, std::size_t &at);

} // namespace coupling
