// Output files are written whole or not at all: to a temporary name, then
// renamed (atomic on POSIX file systems).
#ifndef clbc_io_files_h
#define clbc_io_files_h

#include <functional>
#include <ostream>
#include <string>

namespace clbc::io
{
  /// Writes `path` through `writer`; throws std::runtime_error naming the file.
  void
  write_file_atomically(const std::string &path, const std::function<void(std::ostream &)> &writer);

  /// Creates the directory (and parents); throws naming `entry` on failure.
  void
  ensure_directory(const std::string &path, const std::string &entry);
} // namespace clbc::io

#endif
