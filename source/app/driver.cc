#include <clbc/app/driver.h>
#include <clbc/io/checkpoint_parameters.h>
#include <clbc/io/files.h>
#include <clbc/io/summary.h>
#include <clbc/problems/checkpoint.h>
#include <clbc/problems/dynamic_fracture.h>
#include <clbc/problems/simulation.h>
#include <clbc/problems/uniaxial_test.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/version.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace clbc::app
{
  using namespace dealii;

  namespace
  {
    // The message of a deal.II exception without its source location banner.
    std::string
    message_of(const std::exception &e)
    {
      if (const auto *d = dynamic_cast<const ExceptionBase *>(&e))
        {
          std::ostringstream m;
          d->print_info(m);
          std::string s = m.str();
          while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
            s.pop_back();
          const auto first = s.find_first_not_of(" \n");
          return first == std::string::npos ? std::string(e.what()) :
                                              s.substr(first);
        }
      return e.what();
    }

    void
    apply_override(ParameterHandler &prm, const std::string &text)
    {
      const auto        eq    = text.find('=');
      const std::string path  = Utilities::trim(text.substr(0, eq));
      const std::string value = Utilities::trim(text.substr(eq + 1));
      const auto        parts = Utilities::split_string_list(path, '/');
      try
        {
          for (unsigned int i = 0; i + 1 < parts.size(); ++i)
            prm.enter_subsection(parts[i]);
          prm.set(parts.back(), value);
          for (unsigned int i = 0; i + 1 < parts.size(); ++i)
            prm.leave_subsection();
        }
      catch (const std::exception &e)
        {
          throw std::invalid_argument(
            "--set \"" + text + "\": " + message_of(e) +
            " (clbc --print-parameters lists every entry)");
        }
    }

    // Test hook (tests/bad_input/check_rank_local_error.py): with
    // CLBC_TEST_FAIL_ON_RANK=r, rank r throws a std::logic_error of its own
    // after the set-up of the mesh, while the other ranks go on into the
    // collective calls of the run: the path of an error on one rank only.
    void
    test_hook_fail_on_rank(const MPI_Comm comm)
    {
      const char *rank = std::getenv("CLBC_TEST_FAIL_ON_RANK");
      if (rank != nullptr &&
          std::to_string(Utilities::MPI::this_mpi_process(comm)) == rank)
        throw std::logic_error("CLBC_TEST_FAIL_ON_RANK: a test's error on "
                               "rank " +
                               std::string(rank) + " alone");
    }

    std::string
    now_utc()
    {
      const std::time_t t = std::time(nullptr);
      char              buf[32];
      std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
      return buf;
    }
  } // namespace

  int
  run(int argc, char **argv)
  {
    const MPI_Comm   comm = MPI_COMM_WORLD;
    const bool       root = Utilities::MPI::this_mpi_process(comm) == 0;
    const auto       t0   = std::chrono::steady_clock::now();
    CommandLine      cl;
    ParameterHandler handler;
    problems::Parameters prm;
    problems::Parameters::declare_parameters(handler);
    // A file size limit (ulimit -f) makes writes fail with EFBIG, reported
    // like a full disk, instead of killing the process without a word.
    std::signal(SIGXFSZ, SIG_IGN);

    try
      {
        cl = parse_command_line(argc, argv);
      }
    catch (const std::exception &e)
      {
        if (root)
          std::cerr << "clbc: error: " << e.what() << "\n\n" << usage();
        return 1;
      }
    if (cl.help)
      {
        if (root)
          std::cout << usage();
        return 0;
      }
    if (cl.version)
      {
        if (root)
          std::cout << "clbc " << CLBC_VERSION << " (" << CLBC_GIT_REVISION
                    << ")" << std::endl;
        return 0;
      }
    if (cl.print_parameters)
      {
        if (root)
          handler.print_parameters(
            std::cout,
            (cl.print_format == "json" ? ParameterHandler::OutputStyle::JSON :
                                         ParameterHandler::OutputStyle::PRM) |
              ParameterHandler::OutputStyle::KeepDeclarationOrder);
        return 0;
      }

    // Input: file, then overrides, then validation of every entry. Every
    // rank reads it: the ranks agree on the outcome (a file that one node
    // cannot read would part them).
    std::string input_error;
    try
      {
        std::string prm_directory;
        if (!cl.input_file.empty())
          {
            if (!std::filesystem::is_regular_file(cl.input_file))
              throw std::invalid_argument("cannot open input file '" +
                                          cl.input_file + "'");
            handler.parse_input(cl.input_file);
            prm_directory =
              std::filesystem::absolute(cl.input_file).parent_path().string();
          }
        for (const auto &o : cl.overrides)
          apply_override(handler, o);
        prm.parse_parameters(handler, prm_directory);
      }
    catch (const std::exception &e)
      {
        input_error = message_of(e);
        if (input_error.empty())
          input_error = "unknown error";
      }
    input_error = agreed_error(comm, input_error);
    if (!input_error.empty())
      {
        if (root)
          std::cerr << "clbc: error in the input"
                    << (cl.input_file.empty() ? std::string() :
                                                " '" + cl.input_file + "'")
                    << ": " << input_error << std::endl;
        return 1;
      }

    // A restart: the checkpoint must be readable, a clbc checkpoint and of
    // this input; refused before anything is written.
    problems::RestartOptions restart;
    try
      {
        if (prm.problem.type == "dynamic fracture")
          restart.parameters = io::restart_relevant_parameters(handler);
        if (!cl.restart_file.empty())
          {
            if (prm.problem.type != "dynamic fracture")
              throw problems::CheckpointError(
                "--restart continues dynamic runs only; 'Problem/Type' is '" +
                prm.problem.type + "'");
            problems::check_checkpoint_file(cl.restart_file,
                                            restart.parameters,
                                            prm.time.end_time,
                                            comm);
            restart.restart_file = cl.restart_file;
          }
      }
    catch (const std::exception &e)
      {
        if (root)
          std::cerr << "clbc: error: " << message_of(e) << std::endl;
        return 1;
      }

    ConditionalOStream log(std::cout, root && prm.output.verbosity > 0);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    io::Json           summary;
    summary["program"] = "clbc";
    summary["version"] = CLBC_VERSION;
    summary["git_revision"] = CLBC_GIT_REVISION;
    summary["started"] = now_utc();
    summary["input_file"] =
      cl.input_file.empty() ?
        std::string("(built-in defaults)") :
        std::filesystem::absolute(cl.input_file).string();
    summary["overrides"] = cl.overrides;
    summary["problem"] = prm.problem.type;
    summary["n_ranks"] = Utilities::MPI::n_mpi_processes(comm);
    // The summary's collective part (the memory sum) runs on every rank; the
    // write runs on rank 0 through on_root, so a failed write ends every rank
    // alike and no rank is left alone in a collective.
    auto write_summary = [&](const std::string &status) {
      summary["status"]      = status;
      summary["wall_time_s"] = std::chrono::duration<double>(
                                 std::chrono::steady_clock::now() - t0)
                                 .count();
      Utilities::System::MemoryStats mem;
      Utilities::System::get_memory_stats(mem);
      summary["peak_memory_MiB_all_ranks"] =
        Utilities::MPI::sum(static_cast<double>(mem.VmHWM), comm) / 1024.;
      io::on_root(comm, [&]() {
        io::write_summary_file(prm.output.directory + "/summary.json", summary);
      });
    };
    // The summary of a failed run, from this rank alone (no collective: the
    // ranks may have got here for different reasons); a value that is not
    // finite becomes null, the error names it.
    auto write_failed_summary = [&](const std::string &error) {
      summary["status"] = "failed";
      summary["error"]  = error;
      summary["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
      io::null_non_finite(summary);
      try
        {
          if (std::filesystem::is_directory(prm.output.directory))
            io::write_summary_file(prm.output.directory + "/summary.json",
                                   summary);
        }
      catch (...)
        {}
    };

    // An error on this rank alone (not an AgreedError): the other ranks may
    // be waiting in a collective call this rank will never make, and would
    // wait for ever. Say so, record it from this rank, end the whole job.
    auto end_job = [&](const std::string &error) {
      const std::string rank =
        "rank " + std::to_string(Utilities::MPI::this_mpi_process(comm)) +
        " of " + std::to_string(n_ranks);
      std::cerr << "clbc: error on " << rank << " alone: " << error
                << "\nclbc: the other ranks cannot learn of it: ending the job "
                   "(MPI_Abort)"
                << std::endl;
      write_failed_summary(rank + ": " + error);
      MPI_Abort(comm, 1);
    };

    int exit_code = 0;
    try
      {
        io::on_root(comm, [&]() {
          io::ensure_directory(prm.output.directory, "Output/Directory");
          io::write_file_atomically(
            prm.output.directory + "/parameters_used.prm",
            [&](std::ostream &o) {
              handler.print_parameters(o,
                                       ParameterHandler::OutputStyle::ShortPRM);
            });
        });
        log << "clbc " << CLBC_VERSION << " (" << CLBC_GIT_REVISION << "), "
            << Utilities::MPI::n_mpi_processes(comm) << " MPI rank(s); input "
            << (cl.input_file.empty() ? std::string("built-in defaults") :
                                        cl.input_file)
            << std::endl;

        problems::Simulation      sim(prm, comm, log);
        test_hook_fail_on_rank(comm);
        problems::RegressionLines regression;
        sim.describe(summary);
        io::Json   &results = summary; // key results at the top level, for scripts
        bool        ok      = true;
        std::string why_incomplete;
        if (prm.problem.type == "calibration check")
          problems::run_calibration_check(sim, results, regression);
        else if (prm.problem.type == "stress strain")
          {
            ok = problems::run_stress_strain(sim, results, regression);
            why_incomplete = "the stress-strain curve did not pass its peak (see " +
                             prm.output.directory + "/stress_strain.csv)";
          }
        else
          {
            ok =
              problems::run_dynamic_fracture(sim, results, regression, restart);
            why_incomplete = results.value("stop_reason", std::string("stopped early"));
          }
        if (!prm.output.regression_file.empty())
          io::on_root(comm, [&]() {
            io::write_file_atomically(prm.output.regression_file,
                                      [&](std::ostream &o) {
                                        for (const auto &[k, v] : regression)
                                          o << k << " " << v << "\n";
                                      });
          });
        const bool interrupted = results.value("interrupted", false);
        write_summary(ok          ? "completed" :
                      interrupted ? "interrupted" :
                                    "incomplete"); // the last file
        if (!ok)
          {
            exit_code = interrupted ? 3 : 2;
            if (root)
              std::cerr << "clbc: " << why_incomplete << std::endl;
          }
        log << "Results in "
            << std::filesystem::absolute(prm.output.directory).string()
            << "/ (summary.json"
            << (prm.output.write_vtu &&
                    prm.output.vtu_for(sim.mesh_info.n_cells) ?
                  ", solution.pvd for ParaView" :
                  "")
            << (prm.output.write_vtu &&
                    prm.output.hdf5_for(sim.mesh_info.n_cells) ?
                  ", solution.xdmf for ParaView" :
                  "")
            << "); wall time "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                             t0)
                 .count()
            << " s" << std::endl;
      }
    catch (const std::exception &e)
      {
        // No collective here: the ranks may have got here for different
        // reasons. An error every rank throws alike (AgreedError) ends the
        // run cleanly: rank 0 records the failure if it can; a refused
        // checkpoint leaves the directory (and its summary.json) alone.
        if (n_ranks > 1 && dynamic_cast<const AgreedError *>(&e) == nullptr)
          end_job(message_of(e));
        const bool refused =
          dynamic_cast<const problems::CheckpointError *>(&e) != nullptr;
        if (root)
          std::cerr << "clbc: error: " << message_of(e) << std::endl;
        if (root && !refused)
          write_failed_summary(message_of(e));
        const bool input_error =
          dynamic_cast<const std::invalid_argument *>(&e) != nullptr;
        return input_error ?
                 1 :
                 (dynamic_cast<const std::runtime_error *>(&e) ? 1 : 2);
      }
    catch (...)
      {
        if (n_ranks > 1)
          end_job("an exception of unknown type");
        if (root)
          {
            std::cerr << "clbc: error: an exception of unknown type"
                      << std::endl;
            write_failed_summary("an exception of unknown type");
          }
        return 2;
      }
    return exit_code;
  }
} // namespace clbc::app
