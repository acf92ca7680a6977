// The fully distributed triangulation every run builds, with a constant-time
// lookup of a coarse cell's index from its id.
#ifndef clbc_mesh_triangulation_h
#define clbc_mesh_triangulation_h

#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/tria_description.h>

#include <cstdint>
#include <vector>

namespace clbc::mesh
{
  /// deal.II 9.4's parallel::fullydistributed::Triangulation finds a coarse
  /// cell's index from its id by a binary search over all the rank's coarse
  /// cells, and its create_triangulation() calls that search twice per
  /// comparison while it sorts the description's cells (twice): at 2.5M
  /// cells per rank, 12 % of the whole set-up. This class answers the same
  /// question from buckets of consecutive ids, as many as there are cells,
  /// built from the same description: one or two entries to look at, and
  /// close ids close in memory (a hash table, tried first, lost that
  /// locality in the sorts and saved less). Everything else is deal.II's.
  class Triangulation
    : public dealii::parallel::fullydistributed::Triangulation<3>
  {
  public:
    explicit Triangulation(const MPI_Comm &comm);

    void
    create_triangulation(
      const dealii::TriangulationDescription::Description<3, 3> &description)
      override;

    using dealii::parallel::fullydistributed::Triangulation<
      3>::create_triangulation;

  private:
    unsigned int
    coarse_cell_id_to_coarse_cell_index(
      dealii::types::coarse_cell_id id) const override;

    /// (id, index), sorted by id
    std::vector<std::pair<dealii::types::coarse_cell_id, unsigned int>> by_id;
    /// where the ids first_id + [b, b + 1) * 2^shift begin in by_id
    std::vector<unsigned int>     bucket_begin;
    dealii::types::coarse_cell_id first_id = 0;
    unsigned int                  shift    = 0;
  };
} // namespace clbc::mesh

#endif
