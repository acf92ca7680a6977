// Output files are written whole or not at all: to a temporary name, then
// renamed (atomic on POSIX file systems).
#ifndef clbc_io_files_h
#define clbc_io_files_h

#include <functional>
#include <mpi.h>
#include <ostream>
#include <string>

namespace clbc::io
{
  /// Writes `path` through `writer`; throws std::runtime_error naming the file.
  void
  write_file_atomically(const std::string                         &path,
                        const std::function<void(std::ostream &)> &writer);

  /// Runs `fn` on rank 0 only and makes its failure everyone's: all ranks
  /// throw Agreed<std::runtime_error> with rank 0's message, so no rank is left
  /// waiting in a collective call after an I/O error on rank 0.
  void
  on_root(MPI_Comm comm, const std::function<void()> &fn);

  /// Creates the directory (and parents); throws naming `entry` on failure.
  void
  ensure_directory(const std::string &path, const std::string &entry);
} // namespace clbc::io

#endif
