// One rank's piece of the VTU field output, made from the lattice's flat
// arrays rather than DataOut's patches: each particle the rank's cells use
// is one point (DataOut writes every cell's 4 vertices apart, 4.5 times the
// points of the mesh), the cell fields are VTK cell data, and the arrays go
// to the file as raw appended binary (VTK's XML "appended, raw" encoding),
// so writing a piece is a copy of its arrays, without DataOut's per-cell
// FEValues, base64 or zlib (doc/performance.md, section (k)).
//
// A piece is a snapshot: it owns its data, so it can be written on another
// thread while the time steps change the vectors it was made from.
#ifndef clbc_io_vtu_piece_h
#define clbc_io_vtu_piece_h

#include <clbc/lattice/lattice.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace clbc::io
{
  class VtuPiece
  {
  public:
    /// The rank's piece at displacement u (ghosted): points at the
    /// reference positions of the particles the owned cells use, the owned
    /// cells as positively oriented VTK_TETRA, "displacement" and (if v is
    /// given) "velocity" as point data, NodeFieldOutput::cell_field_names()
    /// as cell data, all in float32 (what DataOut wrote).
    VtuPiece(const lattice::Lattice &lattice, const lattice::Vector &u);
    VtuPiece(const lattice::Lattice           &lattice,
             const lattice::DistributedVector &u,
             const lattice::DistributedVector *v);

    /// The .vtu file of this piece.
    void
    write(std::ostream &out) const;

    /// The .pvtu record naming `pieces` (files relative to it) of pieces
    /// made like this one (the same arrays).
    void
    write_record(std::ostream                   &out,
                 const std::vector<std::string> &pieces) const;

    std::uint64_t
    n_points() const
    {
      return points.size() / 3;
    }
    std::uint64_t
    n_cells() const
    {
      return types.size();
    }

  private:
    template <class VectorType>
    void
    make(const lattice::Lattice &lattice,
         const VectorType       &u,
         const VectorType       *v);

    struct Array
    {
      std::string        name;
      unsigned int       n_components;
      std::vector<float> values;
    };
    std::vector<float>        points;       // 3 per point
    std::vector<std::int32_t> connectivity; // 4 per cell, into the points
    std::vector<std::int32_t> offsets;      // 4, 8, ...
    std::vector<std::uint8_t> types;        // VTK_TETRA = 10 per cell
    std::vector<Array>        point_data, cell_data;
  };
} // namespace clbc::io

#endif
