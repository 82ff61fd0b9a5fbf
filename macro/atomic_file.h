// The one way the project writes an output file that is never half-written:
// the content goes to a hidden temporary beside the file (.NAME.tmp), which is
// flushed to disk (fsync) and renamed to NAME once it is complete (rename
// within a directory is atomic on POSIX file systems), and the directory is
// synced after the rename. A reader sees the old file or the new one, also
// after a crash of the machine. Used by macro (fields), the fe2 run loop
// (curve.csv, summary.json, used.prm), rve's output set (history.csv,
// summary.json, ...), the particle files and the HDF5 files (publish_file).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace macro
{
/// Write `name` through `writer` via the hidden `.name.tmp` and a rename. Throws
/// std::runtime_error naming the file when it cannot be written or renamed
/// (the temporary is removed then; an existing `name` is left as it was).
void write_file_atomically(const std::string &name,
                           const std::function<void(std::ostream &)> &writer);

/// Same for a ready text.
void write_file_atomically(const std::string &name, const std::string &text);

/// One file of write_files_atomically.
struct AtomicFile
{
  std::string name; ///< final path
  std::string text; ///< content
  std::string temp; ///< temporary path beside it ("": the hidden .NAME.tmp)
};

/// Several files as one: every temporary is written and synced first, then
/// they are renamed in the given order (put the file that marks a complete
/// result, e.g. summary.json, last). A failure before the renames leaves every
/// existing file as it was and removes the temporaries; the error names the
/// file.
void write_files_atomically(const std::vector<AtomicFile> &files);

/// Publish a file written by someone else (an HDF5 library, ...): sync
/// `written` to disk, rename it to `target`, sync the directory. Throws
/// std::runtime_error naming both.
void publish_file(const std::string &written, const std::string &target);

/// The hidden temporary of `name`: `.NAME.tmp` in NAME's directory.
std::string temporary_name(const std::string &name);
} // namespace macro
