// SIGTERM, SIGINT and SIGUSR1 as a request to stop at the next step (a batch
// system's notice: Slurm's time limit and scancel send SIGTERM,
// '--signal=USR1@120' SIGUSR1 ahead of it; Ctrl-C): while an instance lives,
// the handler only notes the first signal. Repeats are ignored: a batch
// system signals every process and mpirun forwards the same signal again,
// often while the checkpoint is being written, and the default action would
// kill the rank halfway through it. After a signal the run stops right
// after its checkpoint, so the signals stay ignored until the process ends.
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
    /// Restores the previous handlers; after a signal, ignores these
    /// signals instead (the process is about to end, see above).
    ~StopSignals();
    StopSignals(const StopSignals &) = delete;
    StopSignals &
    operator=(const StopSignals &) = delete;

    /// The first signal this process received (SIGTERM, SIGINT or
    /// SIGUSR1), 0 if none.
    static int
    received();
    /// "SIGTERM", "SIGINT", "SIGUSR1" or "a signal".
    static const char *
    name(int signal);

  private:
    static constexpr int n_signals = 3;
    static const int     signals[n_signals];
    struct sigaction     previous[n_signals];
  };
} // namespace clbc::io

#endif
