#include <clbc/io/files.h>
#include <clbc/io/vtu_output.h>
#include <clbc/lattice/fields.h>

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/numerics/data_out.h>


namespace clbc::io
{
  using namespace dealii;

  VtuOutput::VtuOutput(const std::string &dir, MPI_Comm comm)
    : series(dir, "solution", comm)
  {}

  void
  VtuOutput::write(const lattice::Lattice &lat,
                   const lattice::Vector  &u,
                   const unsigned int      step,
                   const double            time)
  {
    write_step<lattice::Vector>(lat, u, nullptr, step, time);
  }

  void
  VtuOutput::write(const lattice::Lattice           &lat,
                   const lattice::DistributedVector &u,
                   const lattice::DistributedVector &v,
                   const unsigned int                step,
                   const double                      time)
  {
    write_step(lat, u, &v, step, time);
  }

  template <class VectorType>
  void
  VtuOutput::write_step(const lattice::Lattice &lat,
                        const VectorType       &u,
                        const VectorType       *v,
                        const unsigned int      step,
                        const double            time)
  {
    std::vector<double> x;
    lat.positions(u, x);
    const auto fields = lattice::cell_fields(lat, x);

    DataOut<3> data_out;
    data_out.attach_dof_handler(lat.layout().dof_handler());
    const std::vector<DataComponentInterpretation::DataComponentInterpretation>
      kinds(3, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(u,
                             std::vector<std::string>(3, "displacement"),
                             DataOut<3>::type_dof_data,
                             kinds);
    if (v)
      data_out.add_data_vector(*v,
                               std::vector<std::string>(3, "velocity"),
                               DataOut<3>::type_dof_data,
                               kinds);
    data_out.add_data_vector(fields.energy_density,
                             "energy_density",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(fields.max_stretch,
                             "max_bond_stretch",
                             DataOut<3>::type_cell_data);
    // bonds at or past the potential's cut-off (they carry nothing)
    data_out.add_data_vector(fields.n_broken,
                             "broken_bonds",
                             DataOut<3>::type_cell_data);
    // bonds past the crack criterion's 1 + 10 eps_t (Eq. 39)
    data_out.add_data_vector(fields.n_overstretched,
                             "overstretched_bonds",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(fields.damage,
                             "damage",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(fields.material_id,
                             "material_id",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(fields.rank,
                             "mpi_rank",
                             DataOut<3>::type_cell_data);
    const MappingFE<3> mapping(FE_SimplexP<3>(1));
    data_out.build_patches(mapping, 1);

    series.write(
      step,
      time,
      [&](std::ostream &o) { data_out.write_vtu(o); },
      [&](std::ostream &o, const std::vector<std::string> &pieces) {
        data_out.write_pvtu_record(o, pieces);
      });
  }
} // namespace clbc::io
