// Output files that are never half-written: the content goes to the hidden .NAME.tmp,
// which is renamed to NAME once it is complete (rename within a directory is
// atomic on POSIX file systems). A reader sees the old file or the new one.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace macro
{
/// Write `name` through `writer` via the hidden `.name.tmp` and a rename. Throws
/// std::runtime_error naming the file when it cannot be written or renamed
/// (the temporary is removed then; an existing `name` is left as it was).
void write_file_atomically(const std::string &name,
                           const std::function<void(std::ostream &)> &writer);

/// Same for a ready text.
void write_file_atomically(const std::string &name, const std::string &text);
} // namespace macro
