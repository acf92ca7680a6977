// Errors the ranks of a run agree on. An exception thrown on some ranks only
// leaves the others waiting in their next collective call for ever, so the
// driver ends the run cleanly (message, summary.json, exit code) only for
// exceptions marked as thrown on every rank alike; any other exception on a
// run of several ranks ends the whole job with MPI_Abort.
#ifndef clbc_utilities_agreed_error_h
#define clbc_utilities_agreed_error_h

#include <mpi.h>
#include <stdexcept>
#include <string>

namespace clbc
{
  /// The mark of an exception that every rank throws alike: from replicated
  /// input, or after the ranks have exchanged their outcomes. Catch through
  /// `dynamic_cast<const AgreedError *>(&e)` on the std::exception.
  class AgreedError
  {
  public:
    virtual ~AgreedError() = default;
  };

  /// A standard exception `E` marked as agreed, e.g.
  /// `throw Agreed<std::invalid_argument>(message)`.
  template <typename E>
  class Agreed : public E, public AgreedError
  {
  public:
    using E::E;
  };

  /// Collective. Of the ranks whose `error` is not empty, the message of the
  /// one with the smallest `key` (ties: the lowest rank), e.g. the earliest
  /// time at which something fails; "" on every rank if no rank has one.
  std::string
  agreed_error(MPI_Comm comm, const std::string &error, double key = 0.);

  /// Collective: if any rank has an error, every rank throws Agreed<E> with
  /// the message agreed_error() picks.
  template <typename E = std::runtime_error>
  void
  throw_if_any(MPI_Comm comm, const std::string &error, const double key = 0.)
  {
    const std::string agreed = agreed_error(comm, error, key);
    if (!agreed.empty())
      throw Agreed<E>(agreed);
  }
} // namespace clbc

#endif
