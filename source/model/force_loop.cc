#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace clbc::model
{
  namespace
  {
    // An edge record's key: its nodes (first < second) and its cell's group.
    struct EdgeKey
    {
      std::uint64_t nodes;
      unsigned int  group;
      bool
      operator==(const EdgeKey &o) const
      {
        return nodes == o.nodes && group == o.group;
      }
    };
    struct EdgeKeyHash
    {
      std::size_t
      operator()(const EdgeKey &k) const
      {
        // group < 2^16: mixed into the top bits (an equal hash only costs a
        // comparison)
        return std::hash<std::uint64_t>()(k.nodes ^
                                          (std::uint64_t(k.group) << 48));
      }
    };
  } // namespace

  TetLattice
  TetLattice::build(const unsigned int               n_nodes,
                    const std::vector<double>       &X,
                    const std::vector<int>          &cell_nodes,
                    const std::vector<double>       &a,
                    const std::vector<double>       &b,
                    const std::vector<int>          &cell_group,
                    const std::vector<std::uint8_t> &node_is_ghost,
                    const std::vector<unsigned int> &cell_part_begin,
                    const unsigned int               chunk_batches,
                    const bool                       reuse_record_slots)
  {
    const unsigned int n_cells = cell_nodes.size() / 4;
    if (X.size() != 3 * n_nodes || cell_nodes.size() != 4 * n_cells ||
        a.size() != n_cells || b.size() != n_cells ||
        !(cell_group.empty() || cell_group.size() == n_cells) ||
        !(node_is_ghost.empty() || node_is_ghost.size() == n_nodes))
      throw std::invalid_argument(
        "TetLattice::build: inconsistent array sizes");
    const std::vector<unsigned int> parts =
      cell_part_begin.empty() ? std::vector<unsigned int>{0, n_cells} :
                                cell_part_begin;
    if (parts.size() < 2 || parts.front() != 0 || parts.back() != n_cells ||
        !std::is_sorted(parts.begin(), parts.end()))
      throw std::invalid_argument(
        "TetLattice::build: cell parts must be increasing offsets from 0 to "
        "the number of cells");
    if (chunk_batches == 0)
      throw std::invalid_argument("TetLattice::build: chunks of 0 batches");
    TetLattice L;
    L.n_nodes = n_nodes;
    L.X       = X;
    // nodes in increasing order: each cell edge then runs like its record
    L.cell_nodes.assign(cell_nodes.begin(), cell_nodes.end());
    for (unsigned int c = 0; c < n_cells; ++c)
      std::sort(&L.cell_nodes[4 * c], &L.cell_nodes[4 * c] + 4);
    L.cell_a = a;
    L.cell_b = b;
    L.cell_group =
      cell_group.empty() ? std::vector<int>(n_cells, 0) : cell_group;
    L.cell_edges.resize(6 * n_cells);
    L.cell_c0.resize(12 * n_cells);

    int max_group = 0;
    for (const int g : L.cell_group)
      {
        if (g < 0 || g >= static_cast<int>(max_groups))
          throw std::invalid_argument("TetLattice::build: material group " +
                                      std::to_string(g) + " outside [0, " +
                                      std::to_string(max_groups) + ")");
        max_group = std::max(max_group, g);
      }
    const unsigned int n_groups = max_group + 1;

    // First the edge records in the order the cells first reach them, each
    // with its group and its index within the group; then group-major.
    std::vector<int>          tmp_nodes;
    std::vector<double>       tmp_inv_l0, tmp_a;
    std::vector<unsigned int> tmp_group, tmp_rank, tmp_first_cell;
    std::vector<std::uint8_t> tmp_ghost;
    // per group and class (0: no ghost node, 1: a ghost node)
    std::vector<unsigned int> group_count(2 * n_groups, 0);

    const CellTopology &tet = CellTopology::tetrahedron();
    std::unordered_map<EdgeKey, unsigned int, EdgeKeyHash> edge_id;
    edge_id.reserve(2 * n_cells);
    for (unsigned int c = 0; c < n_cells; ++c)
      {
        const unsigned int g = L.cell_group[c];
        double             Xc[12], inv_l0[6];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            Xc[3 * v + k] = X[3 * L.cell_nodes[4 * c + v] + k];
        compute_reference_geometry(tet, Xc, inv_l0, &L.cell_c0[12 * c]);
        for (int e = 0; e < 6; ++e)
          {
            const int n0 = L.cell_nodes[4 * c + tet.edges()[e].first];
            const int n1 = L.cell_nodes[4 * c + tet.edges()[e].second];
            if (!(n0 < n1))
              throw std::invalid_argument("TetLattice::build: cell " +
                                          std::to_string(c) + " holds node " +
                                          std::to_string(n0) + " twice");
            const EdgeKey key{(std::uint64_t(n0) << 32) | std::uint32_t(n1), g};
            auto [it, inserted] = edge_id.emplace(key, tmp_inv_l0.size());
            if (inserted)
              {
                tmp_nodes.push_back(n0);
                tmp_nodes.push_back(n1);
                tmp_inv_l0.push_back(inv_l0[e]);
                tmp_a.push_back(0.);
                const std::uint8_t ghost =
                  !node_is_ghost.empty() &&
                  (node_is_ghost[n0] != 0 || node_is_ghost[n1] != 0);
                tmp_group.push_back(g);
                tmp_ghost.push_back(ghost);
                tmp_rank.push_back(group_count[2 * g + ghost]++);
                tmp_first_cell.push_back(c);
              }
            tmp_a[it->second] += a[c];
            L.cell_edges[6 * c + e] = it->second;
          }
      }

    L.group_edge_begin.assign(n_groups + 1, 0);
    L.group_edge_split.assign(n_groups, 0);
    for (unsigned int g = 0; g < n_groups; ++g)
      {
        L.group_edge_split[g] = L.group_edge_begin[g] + group_count[2 * g];
        L.group_edge_begin[g + 1] =
          L.group_edge_split[g] + group_count[2 * g + 1];
      }
    const unsigned int        n_edges = tmp_inv_l0.size();
    std::vector<unsigned int> position(n_edges);
    for (unsigned int e = 0; e < n_edges; ++e)
      position[e] = (tmp_ghost[e] ? L.group_edge_split[tmp_group[e]] :
                                    L.group_edge_begin[tmp_group[e]]) +
                    tmp_rank[e];
    L.edge_nodes.resize(2 * n_edges);
    L.edge_inv_l0.resize(n_edges);
    L.edge_a.resize(n_edges);
    for (unsigned int e = 0; e < n_edges; ++e)
      {
        const unsigned int p    = position[e];
        L.edge_nodes[2 * p]     = tmp_nodes[2 * e];
        L.edge_nodes[2 * p + 1] = tmp_nodes[2 * e + 1];
        L.edge_inv_l0[p]        = tmp_inv_l0[e];
        L.edge_a[p]             = tmp_a[e];
      }
    for (int &e : L.cell_edges)
      e = position[e];
    L.edge_offset[0].resize(n_edges);
    L.edge_offset[1].resize(n_edges);
    for (unsigned int e = 0; e < n_edges; ++e)
      for (int k = 0; k < 2; ++k)
        L.edge_offset[k][e] = 3 * L.edge_nodes[2 * e + k];

    // the angle pass's lane-major batches
    constexpr unsigned int W = simd::width;
    static_assert(sizeof(EdgeScratch::Edge) == 8 * sizeof(double));
    if (8. * n_edges > double(std::numeric_limits<int>::max()))
      throw std::invalid_argument(
        "TetLattice::build: too many edges for 32-bit record offsets");
    L.part_cell_begin = parts;
    L.part_batch_begin.assign(1, 0);
    for (unsigned int p = 0; p + 1 < parts.size(); ++p)
      L.part_batch_begin.push_back(L.part_batch_begin.back() +
                                   (parts[p + 1] - parts[p] + W - 1) / W);
    const unsigned int n_batches = L.part_batch_begin.back();
    L.batch_width                = W;
    L.batch_edge_offset.resize(6 * W * n_batches);
    L.batch_c0.resize(12 * W * n_batches);
    L.batch_a.resize(W * n_batches);
    L.batch_b.resize(W * n_batches);
    for (unsigned int p = 0; p + 1 < parts.size(); ++p)
      for (unsigned int k = L.part_batch_begin[p];
           k < L.part_batch_begin[p + 1];
           ++k)
        for (unsigned int l = 0; l < W; ++l)
          {
            // padding lanes: the part's last cell with a = b = 0
            const unsigned int c0 =
              parts[p] + W * (k - L.part_batch_begin[p]) + l;
            const bool         real = c0 < parts[p + 1];
            const unsigned int c    = real ? c0 : parts[p + 1] - 1;
            for (int e = 0; e < 6; ++e)
              L.batch_edge_offset[(6 * k + e) * W + l] =
                L.cell_edges[6 * c + e]; // the record's offset below
            for (int t = 0; t < 12; ++t)
              L.batch_c0[(12 * k + t) * W + l] = L.cell_c0[12 * c + t];
            L.batch_a[W * k + l] = real ? L.cell_a[c] : 0.;
            L.batch_b[W * k + l] = real ? L.cell_b[c] : 0.;
          }

    // the chunks: at most chunk_batches batches each, within one part
    std::vector<unsigned int> batch_chunk(n_batches);
    L.part_chunk_begin.assign(1, 0);
    L.chunk_batch_begin.clear();
    for (unsigned int p = 0; p + 1 < parts.size(); ++p)
      {
        for (unsigned int k = L.part_batch_begin[p];
             k < L.part_batch_begin[p + 1];
             ++k)
          {
            if ((k - L.part_batch_begin[p]) % chunk_batches == 0)
              L.chunk_batch_begin.push_back(k);
            batch_chunk[k] = L.chunk_batch_begin.size() - 1;
          }
        L.part_chunk_begin.push_back(L.chunk_batch_begin.size());
      }
    L.chunk_batch_begin.push_back(n_batches);
    const unsigned int n_chunks = L.n_chunks();
    // the records each chunk's cells reach first, per group and class: the
    // cells run in storage order, and so do the records within a class
    std::vector<unsigned int> cell_chunk(n_cells);
    for (unsigned int p = 0; p + 1 < parts.size(); ++p)
      for (unsigned int c = parts[p]; c < parts[p + 1]; ++c)
        cell_chunk[c] = batch_chunk[L.part_batch_begin[p] + (c - parts[p]) / W];
    L.chunk_edge_end.assign(2 * n_groups * n_chunks, 0);
    for (unsigned int e = 0; e < n_edges; ++e)
      ++L.chunk_edge_end[2 * n_groups * cell_chunk[tmp_first_cell[e]] +
                         2 * tmp_group[e] + tmp_ghost[e]];
    for (unsigned int g = 0; g < n_groups; ++g)
      for (unsigned int k = 0; k < 2; ++k)
        {
          unsigned int end =
            k == 0 ? L.group_edge_begin[g] : L.group_edge_split[g];
          for (unsigned int i = 0; i < n_chunks; ++i)
            {
              end += L.chunk_edge_end[2 * n_groups * i + 2 * g + k];
              L.chunk_edge_end[2 * n_groups * i + 2 * g + k] = end;
            }
        }

    // Record slots: an edge's record is written by the chunk whose cells
    // reach it first and read until the last one that does; a slot freed
    // then is reused (last freed, first reused), so the records in use stay
    // about as many as the edges between the cells done and those to come,
    // and in the L2 cache (a record per edge would stream the whole array)
    std::vector<unsigned int> last_chunk(n_edges, 0);
    for (unsigned int c = 0; c < n_cells; ++c)
      for (int e = 0; e < 6; ++e)
        last_chunk[L.cell_edges[6 * c + e]] =
          std::max(last_chunk[L.cell_edges[6 * c + e]], cell_chunk[c]);
    std::vector<std::vector<unsigned int>> freed_after(n_chunks);
    for (unsigned int e = 0; e < n_edges; ++e)
      freed_after[last_chunk[e]].push_back(e);
    std::vector<int>          slot(n_edges, -1);
    std::vector<unsigned int> free_slots;
    unsigned int              n_slots = 0;
    for (unsigned int i = 0; i < n_chunks; ++i)
      {
        for (unsigned int g = 0; g < n_groups; ++g)
          for (unsigned int k = 0; k < 2; ++k)
            {
              const auto [begin, end] = L.chunk_edge_range(i, g, k);
              for (unsigned int e = begin; e < end; ++e)
                if (!reuse_record_slots || free_slots.empty())
                  slot[e] = n_slots++;
                else
                  {
                    slot[e] = free_slots.back();
                    free_slots.pop_back();
                  }
            }
        for (const unsigned int e : freed_after[i])
          free_slots.push_back(slot[e]);
      }
    L.n_record_slots = n_slots;
    L.edge_record.resize(n_edges);
    for (unsigned int e = 0; e < n_edges; ++e)
      {
        if (slot[e] < 0)
          throw std::logic_error("TetLattice::build: edge " +
                                 std::to_string(e) + " has no record slot");
        L.edge_record[e] = 8 * slot[e];
      }
    for (unsigned int k = 0; k < n_batches; ++k)
      for (unsigned int i = 0; i < 6 * W; ++i)
        L.batch_edge_offset[6 * W * k + i] =
          L.edge_record[L.batch_edge_offset[6 * W * k + i]];
    return L;
  }

  void
  TetLattice::use_single_precision_cosines()
  {
    if (!batch_c0_single.empty()) // already (batch_c0 is gone)
      return;
    batch_c0_single.assign(batch_c0.begin(), batch_c0.end());
    hot_vector<double>().swap(batch_c0);
  }

} // namespace clbc::model
