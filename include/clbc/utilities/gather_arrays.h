// Every rank's array of plain values, joined in rank order, by MPI_Gatherv
// and MPI_Allgatherv: deal.II's Utilities::MPI::gather and all_gather pack
// each array through boost::serialization and zlib, which costs more than
// the crack scans that send a few values every few steps.
#ifndef clbc_utilities_gather_arrays_h
#define clbc_utilities_gather_arrays_h

#include <cstddef>
#include <mpi.h>
#include <type_traits>
#include <vector>

namespace clbc::utilities
{
  namespace internal
  {
    // the byte counts of all ranks and their offsets (n_ranks + 1)
    inline void
    byte_layout(const std::vector<int> &counts, std::vector<int> &offsets)
    {
      offsets.assign(counts.size() + 1, 0);
      for (std::size_t r = 0; r < counts.size(); ++r)
        offsets[r + 1] = offsets[r] + counts[r];
    }
  } // namespace internal

  /// On `root`, the arrays of all ranks one after the other in rank order;
  /// empty elsewhere. Collective over comm.
  template <class T>
  std::vector<T>
  gather_arrays(const MPI_Comm comm, const std::vector<T> &mine, const int root)
  {
    static_assert(std::is_trivially_copyable_v<T>);
    int n_ranks, rank;
    MPI_Comm_size(comm, &n_ranks);
    MPI_Comm_rank(comm, &rank);
    const int        bytes = static_cast<int>(mine.size() * sizeof(T));
    std::vector<int> counts(rank == root ? n_ranks : 0), offsets;
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
    internal::byte_layout(counts, offsets);
    std::vector<T> all(rank == root ? offsets.back() / sizeof(T) : 0);
    MPI_Gatherv(mine.data(),
                bytes,
                MPI_BYTE,
                all.data(),
                counts.data(),
                offsets.data(),
                MPI_BYTE,
                root,
                comm);
    return all;
  }

  /// On every rank, the arrays of all ranks one after the other in rank
  /// order; with `mine_at`, where this rank's begins in it. Collective over
  /// comm.
  template <class T>
  std::vector<T>
  all_gather_arrays(const MPI_Comm        comm,
                    const std::vector<T> &mine,
                    std::size_t          *mine_at = nullptr)
  {
    static_assert(std::is_trivially_copyable_v<T>);
    int n_ranks, rank;
    MPI_Comm_size(comm, &n_ranks);
    MPI_Comm_rank(comm, &rank);
    const int        bytes = static_cast<int>(mine.size() * sizeof(T));
    std::vector<int> counts(n_ranks), offsets;
    MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    internal::byte_layout(counts, offsets);
    if (mine_at != nullptr)
      *mine_at = offsets[rank] / sizeof(T);
    std::vector<T> all(offsets.back() / sizeof(T));
    MPI_Allgatherv(mine.data(),
                   bytes,
                   MPI_BYTE,
                   all.data(),
                   counts.data(),
                   offsets.data(),
                   MPI_BYTE,
                   comm);
    return all;
  }
} // namespace clbc::utilities

#endif
