// The built-in box and its dynamic loads, set up from the text of a .prm
// (its Mesh, Problem and Loads subsections), for the load tests
// (test_traction_layers.cc, test_load_evaluation.cc).
#ifndef clbc_tests_loads_box_loads_h
#define clbc_tests_loads_box_loads_h

#include <clbc/loads/dynamic_loads.h>
#include <clbc/problems/simulation.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

namespace box_loads
{
  using namespace dealii;
  using namespace clbc;

  struct BoxLoads
  {
    ParameterHandler                      handler;
    problems::Parameters                  prm;
    std::ostringstream                    sink;
    ConditionalOStream                    log{sink, false};
    std::unique_ptr<problems::Simulation> sim;
    std::unique_ptr<loads::DynamicLoads>  loads;

    /// `prm_text` without an Output subsection: the output goes to the
    /// temporary directory
    explicit BoxLoads(const std::string &prm_text)
    {
      problems::Parameters::declare_parameters(handler);
      handler.parse_input_from_string(
        prm_text + "subsection Output\n  set Directory = " +
        std::filesystem::temp_directory_path().string() + "\nend\n");
      prm.parse_parameters(handler, ".");
      sim   = std::make_unique<problems::Simulation>(prm, MPI_COMM_WORLD, log);
      loads = std::make_unique<loads::DynamicLoads>(
        prm.loads,
        *sim->layout,
        [this](const loads::Target &t, unsigned int c, const std::string &e) {
          return sim->boundary_dofs(t.boundary_id, c, e);
        });
    }
  };
} // namespace box_loads

#endif
