#include <clbc/app/driver.h>

#include <stdexcept>

namespace clbc::app
{
  std::string
  usage()
  {
    return "Usage: clbc [options] [input.prm]\n"
           "\n"
           "Correlated lattice bond cell simulation of brittle solids. Without an input\n"
           "file, runs the built-in defaults (the calibration check on a small box).\n"
           "\n"
           "Options:\n"
           "  -h, --help                 this text\n"
           "  --version                  program version and git revision\n"
           "  --print-parameters         write every parameter with its default value,\n"
           "                             unit and documentation (a complete .prm file);\n"
           "                             --print-parameters=json adds the valid ranges\n"
           "  --set \"Section/Entry=value\" override an entry of the input file; repeatable;\n"
           "                             nested sections as \"A/B/Entry=value\"\n"
           "  --restart FILE             continue a dynamic run from its checkpoint FILE\n"
           "                             (checkpoint_<step>.h5), with the input it was\n"
           "                             written with ('Time/End time', 'Output' and\n"
           "                             'Checkpoint' entries may change)\n"
           "\n"
           "Results go to Output/Directory: summary.json, CSV series, VTU/PVTU/PVD files.\n"
           "Run in parallel with: mpirun -np N clbc input.prm\n"
           "Exit codes: 0 completed, 1 bad input or set-up failure, 2 the run stopped\n"
           "early, 3 stopped by SIGTERM/SIGINT/SIGUSR1 after writing a checkpoint.\n";
  }

  CommandLine
  parse_command_line(const int argc, char **argv)
  {
    CommandLine cl;
    for (int i = 1; i < argc; ++i)
      {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help")
          cl.help = true;
        else if (a == "--version")
          cl.version = true;
        else if (a == "--print-parameters" || a == "--print-parameters=prm")
          cl.print_parameters = true;
        else if (a == "--print-parameters=json")
          cl.print_parameters = true, cl.print_format = "json";
        else if (a == "--set" || a.rfind("--set=", 0) == 0)
          {
            std::string v;
            if (a == "--set")
              {
                if (i + 1 >= argc)
                  throw std::invalid_argument(
                    "--set needs a value \"Section/Entry=value\"");
                v = argv[++i];
              }
            else
              v = a.substr(6);
            if (v.find('=') == std::string::npos ||
                v.find('/') == std::string::npos || v.find('/') > v.find('='))
              throw std::invalid_argument(
                "--set \"" + v + "\": expected \"Section/Entry=value\"");
            cl.overrides.push_back(v);
          }
        else if (a == "--restart" || a.rfind("--restart=", 0) == 0)
          {
            if (a == "--restart")
              {
                if (i + 1 >= argc)
                  throw std::invalid_argument(
                    "--restart needs a checkpoint file (checkpoint_<step>.h5)");
                cl.restart_file = argv[++i];
              }
            else
              cl.restart_file = a.substr(10);
            if (cl.restart_file.empty())
              throw std::invalid_argument(
                "--restart needs a checkpoint file (checkpoint_<step>.h5)");
          }
        else if (!a.empty() && a[0] == '-')
          throw std::invalid_argument("unknown option '" + a +
                                      "' (see clbc --help)");
        else if (!cl.input_file.empty())
          throw std::invalid_argument("more than one input file: '" +
                                      cl.input_file + "' and '" + a + "'");
        else
          cl.input_file = a;
      }
    return cl;
  }
} // namespace clbc::app
