#include <clbc/mesh/triangulation.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>

namespace clbc::mesh
{
  using namespace dealii;

  Triangulation::Triangulation(const MPI_Comm &comm)
    : parallel::fullydistributed::Triangulation<3>(comm)
  {}

  void
  Triangulation::create_triangulation(
    const TriangulationDescription::Description<3, 3> &description)
  {
    AssertThrow(
      description.coarse_cell_index_to_coarse_cell_id.size() ==
        description.coarse_cells.size(),
      ExcMessage(
        "a description with " +
        std::to_string(description.coarse_cells.size()) + " coarse cells and " +
        std::to_string(description.coarse_cell_index_to_coarse_cell_id.size()) +
        " coarse cell ids"));
    const auto &ids = description.coarse_cell_index_to_coarse_cell_id;
    by_id.resize(ids.size());
    for (unsigned int i = 0; i < ids.size(); ++i)
      by_id[i] = {ids[i], i};
    // deal.II makes a rank without cells a dummy cell of invalid id
    if (description.coarse_cell_vertices.empty())
      by_id.assign(1, {numbers::invalid_coarse_cell_id, 0});
    // our descriptions list the coarse cells by increasing id already
    if (!std::is_sorted(by_id.begin(), by_id.end()))
      std::sort(by_id.begin(), by_id.end());
    for (std::size_t i = 1; i < by_id.size(); ++i)
      AssertThrow(by_id[i].first != by_id[i - 1].first,
                  ExcMessage("coarse cell id " +
                             std::to_string(by_id[i].first) +
                             " twice in the description"));
    // buckets of 2^shift consecutive ids, about as many as there are cells
    first_id                 = by_id.front().first;
    const std::uint64_t span = by_id.back().first - first_id;
    shift                    = 0;
    while ((span >> shift) > by_id.size())
      ++shift;
    bucket_begin.assign((span >> shift) + 2, 0);
    for (const auto &e : by_id)
      ++bucket_begin[((e.first - first_id) >> shift) + 1];
    for (std::size_t b = 1; b < bucket_begin.size(); ++b)
      bucket_begin[b] += bucket_begin[b - 1];
    parallel::fullydistributed::Triangulation<3>::create_triangulation(
      description);
  }

  unsigned int
  Triangulation::coarse_cell_id_to_coarse_cell_index(
    const types::coarse_cell_id id) const
  {
    AssertThrow(!by_id.empty(),
                ExcMessage("a coarse cell looked up before the triangulation "
                           "was made"));
    const std::uint64_t b =
      id >= first_id ? std::uint64_t(id - first_id) >> shift : ~0ULL;
    if (b < bucket_begin.size() - 1)
      {
        const auto end = by_id.begin() + bucket_begin[b + 1];
        const auto it  = std::lower_bound(
          by_id.begin() + bucket_begin[b],
          end,
          id,
          [](const std::pair<types::coarse_cell_id, unsigned int> &e,
             const types::coarse_cell_id &v) { return e.first < v; });
        if (it != end && it->first == id)
          return it->second;
      }
    AssertThrow(false,
                ExcMessage("coarse cell id " + std::to_string(id) +
                           " is not on this rank"));
    return numbers::invalid_unsigned_int;
  }
} // namespace clbc::mesh
