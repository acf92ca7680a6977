#include <clbc/lattice/fields.h>

#include <deal.II/base/mpi.h>


namespace clbc::lattice
{
  using namespace dealii;

  CellFields
  cell_fields(const Lattice &lattice, const std::vector<double> &x)
  {
    const auto        &lat = lattice.arrays();
    const unsigned int n_active =
      lattice.layout().dof_handler().get_triangulation().n_active_cells();
    CellFields F;
    for (auto *v : {&F.energy_density,
                    &F.max_stretch,
                    &F.n_broken,
                    &F.n_overstretched,
                    &F.damage,
                    &F.material_id,
                    &F.rank})
      v->reinit(n_active);
    F.rank = Utilities::MPI::this_mpi_process(lattice.layout().communicator());
    std::vector<std::uint8_t> flagged;
    lattice.flag_crack_candidates(x.data(), flagged);
    std::visit(
      [&](const auto &pots) {
        for (unsigned int c = 0; c < lat.n_cells(); ++c)
          {
            const int   g = lat.cell_group[c];
            const auto &p = pots[g];
            const auto  d =
              model::evaluate_tet(p, lat, c, x.data(), nullptr, nullptr);
            const unsigned int k = lattice.cell_active_index()[c];
            // strain energy: relative to the (cohesive, negative) energy at
            // rest
            const double W0     = 6. * lat.cell_a[c] * p.pair(1.).v;
            F.energy_density[k] = (d.energy - W0) / lattice.cell_volume()[c];
            F.max_stretch[k]    = d.max_stretch;
            F.n_broken[k]       = d.n_broken;
            F.damage[k]         = d.n_broken / 6.;
            F.material_id[k]    = lattice.group_material_ids()[g];
            unsigned int n_over = 0;
            if (lattice.n_flagged_bonds(c, flagged) > 0)
              {
                double rt[6], threshold[6];
                lattice.reduced_stretches(c, x.data(), rt);
                lattice.crack_thresholds(c, threshold);
                for (unsigned int e = 0; e < 6; ++e)
                  n_over += rt[e] > threshold[e];
              }
            F.n_overstretched[k] = n_over;
          }
      },
      lattice.potentials());
    return F;
  }
} // namespace clbc::lattice
