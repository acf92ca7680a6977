#include <clbc/io/stop_signals.h>

namespace clbc::io
{
  namespace
  {
    volatile std::sig_atomic_t pending = 0;

    extern "C" void
    on_stop_signal(const int signal)
    {
      // the first one counts; repeats change nothing (async-signal-safe)
      if (pending == 0)
        pending = signal;
    }
  } // namespace

  const int StopSignals::signals[StopSignals::n_signals] = {SIGTERM,
                                                            SIGINT,
                                                            SIGUSR1};

  StopSignals::StopSignals()
  {
    pending            = 0;
    struct sigaction a = {};
    a.sa_handler       = on_stop_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART; // system calls (MPI, file writes) go on
    for (int k = 0; k < n_signals; ++k)
      sigaction(signals[k], &a, &previous[k]);
  }

  StopSignals::~StopSignals()
  {
    struct sigaction ignore = {};
    ignore.sa_handler       = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    for (int k = 0; k < n_signals; ++k)
      sigaction(signals[k], pending != 0 ? &ignore : &previous[k], nullptr);
  }

  int
  StopSignals::received()
  {
    return pending;
  }

  const char *
  StopSignals::name(const int signal)
  {
    return signal == SIGTERM ? "SIGTERM" :
           signal == SIGINT  ? "SIGINT" :
           signal == SIGUSR1 ? "SIGUSR1" :
                               "a signal";
  }
} // namespace clbc::io
