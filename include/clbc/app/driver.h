// The clbc program: command line, parameter file, the run, summary.json.
#ifndef clbc_app_driver_h
#define clbc_app_driver_h

#include <string>
#include <vector>

namespace clbc::app
{
  struct CommandLine
  {
    bool                     help             = false;
    bool                     version          = false;
    bool                     print_parameters = false;
    std::string              print_format     = "prm"; // prm or json
    std::string              input_file; // empty: built-in defaults
    std::vector<std::string> overrides;  // "Subsection/Entry=value"
    std::string              restart_file; // --restart: a checkpoint
  };

  /// Throws std::invalid_argument for unknown options or missing values.
  CommandLine
  parse_command_line(int argc, char **argv);

  std::string
  usage();

  /// Runs the program; returns the process exit code (0 success, 1 bad input
  /// or set-up failure, 2 the computation failed, 3 stopped by SIGTERM,
  /// SIGINT or SIGUSR1 after writing a checkpoint). On several ranks, an
  /// exception that is not an AgreedError ends the job with MPI_Abort.
  int
  run(int argc, char **argv);
} // namespace clbc::app

#endif
