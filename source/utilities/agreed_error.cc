#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <limits>

namespace clbc
{
  std::string
  agreed_error(const MPI_Comm comm, const std::string &error, const double key)
  {
    // +inf marks "no error"; a real key is clamped below it (and NaN, which
    // compares false, to the largest finite key)
    constexpr double none = std::numeric_limits<double>::infinity();
    struct
    {
      double value;
      int    rank;
    } mine{error.empty() ? none :
                           (key < std::numeric_limits<double>::max() ?
                              key :
                              std::numeric_limits<double>::max()),
           static_cast<int>(dealii::Utilities::MPI::this_mpi_process(comm))},
      first;
    MPI_Allreduce(&mine, &first, 1, MPI_DOUBLE_INT, MPI_MINLOC, comm);
    if (first.value == none)
      return "";
    std::string message =
      dealii::Utilities::MPI::broadcast(comm,
                                        error,
                                        static_cast<unsigned int>(first.rank));
    return message.empty() ? std::string("unknown error") : message;
  }
} // namespace clbc
