#include <clbc/mesh/triangulation.h>

#include <deal.II/base/exceptions.h>

namespace clbc::mesh
{
  using namespace dealii;

  namespace
  {
    // Fibonacci hashing: the top bits of id x 2^64 / golden ratio.
    std::size_t
    slot_of(const types::coarse_cell_id id, const unsigned int shift)
    {
      return (std::uint64_t(id) * 0x9E3779B97F4A7C15ULL) >> shift;
    }
  } // namespace

  Triangulation::Triangulation(const MPI_Comm &comm)
    : parallel::fullydistributed::Triangulation<3>(comm)
  {}

  void
  Triangulation::create_triangulation(
    const TriangulationDescription::Description<3, 3> &description)
  {
    ids = description.coarse_cell_index_to_coarse_cell_id;
    // deal.II makes a rank without cells a dummy cell of invalid id
    if (description.coarse_cell_vertices.empty())
      ids.assign(1, numbers::invalid_coarse_cell_id);
    unsigned int bits = 1;
    while ((std::size_t(1) << bits) < 2 * ids.size())
      ++bits;
    shift = 64 - bits;
    slots.assign(std::size_t(1) << bits, 0);
    const std::size_t mask = slots.size() - 1;
    for (unsigned int i = 0; i < ids.size(); ++i)
      {
        std::size_t s = slot_of(ids[i], shift);
        while (slots[s] != 0)
          {
            AssertThrow(ids[slots[s] - 1] != ids[i],
                        ExcMessage("coarse cell id " + std::to_string(ids[i]) +
                                   " twice in the description"));
            s = (s + 1) & mask;
          }
        slots[s] = i + 1;
      }
    parallel::fullydistributed::Triangulation<3>::create_triangulation(
      description);
  }

  unsigned int
  Triangulation::coarse_cell_id_to_coarse_cell_index(
    const types::coarse_cell_id id) const
  {
    AssertThrow(!slots.empty(),
                ExcMessage("a coarse cell looked up before the triangulation "
                           "was made"));
    const std::size_t mask = slots.size() - 1;
    for (std::size_t s = slot_of(id, shift);; s = (s + 1) & mask)
      {
        const unsigned int i = slots[s];
        if (i == 0)
          break;
        if (ids[i - 1] == id)
          return i - 1;
      }
    AssertThrow(false,
                ExcMessage("coarse cell id " + std::to_string(id) +
                           " is not on this rank"));
    return numbers::invalid_unsigned_int;
  }
} // namespace clbc::mesh
