#include <clbc/io/stop_signals.h>

namespace clbc::io
{
  namespace
  {
    volatile std::sig_atomic_t pending = 0;

    extern "C" void
    on_stop_signal(const int signal)
    {
      if (pending != 0)
        {
          // asked twice: stop now (both calls are async-signal-safe)
          std::signal(signal, SIG_DFL);
          std::raise(signal);
          return;
        }
      pending = signal;
    }
  } // namespace

  StopSignals::StopSignals()
  {
    pending            = 0;
    struct sigaction a = {};
    a.sa_handler       = on_stop_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART; // system calls (MPI, file writes) go on
    sigaction(SIGTERM, &a, &previous_term);
    sigaction(SIGINT, &a, &previous_int);
  }

  StopSignals::~StopSignals()
  {
    sigaction(SIGTERM, &previous_term, nullptr);
    sigaction(SIGINT, &previous_int, nullptr);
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
                               "a signal";
  }
} // namespace clbc::io
