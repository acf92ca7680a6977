// SIGTERM and SIGINT as a request to stop at the next step (a batch
// system's notice, Ctrl-C): while an instance lives, the handler only notes
// the signal; a second one before the run has stopped ends the process the
// default way.
#ifndef clbc_io_stop_signals_h
#define clbc_io_stop_signals_h

#include <csignal>

namespace clbc::io
{
  class StopSignals
  {
  public:
    /// Installs the handlers (and forgets earlier signals).
    StopSignals();
    /// Restores the previous handlers.
    ~StopSignals();
    StopSignals(const StopSignals &) = delete;
    StopSignals &
    operator=(const StopSignals &) = delete;

    /// The signal this process received (SIGTERM or SIGINT), 0 if none.
    static int
    received();
    /// "SIGTERM", "SIGINT" or "a signal".
    static const char *
    name(int signal);

  private:
    struct sigaction previous_term, previous_int;
  };
} // namespace clbc::io

#endif
