#include <clbc/io/node_field_output.h>
#include <clbc/io/vtu_piece.h>
#include <clbc/lattice/fields.h>

#include <cstring>
#include <limits>
#include <stdexcept>

namespace clbc::io
{
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
                "the VTU pieces are written as LittleEndian raw binary");

  namespace
  {
    constexpr std::uint8_t vtk_tetra = 10;

    template <class T>
    const char *
    vtk_type()
    {
      if constexpr (std::is_same_v<T, float>)
        return "Float32";
      else if constexpr (std::is_same_v<T, std::int32_t>)
        return "Int32";
      else
        return "UInt8";
    }

    // The appended-data block: each array as its byte count (UInt64, the
    // header_type) and its bytes; the XML names each by its offset.
    class Appended
    {
    public:
      template <class T>
      std::uint64_t
      add(const std::vector<T> &a)
      {
        const std::uint64_t at = size;
        blocks.push_back({a.data(), a.size() * sizeof(T)});
        size += sizeof(std::uint64_t) + a.size() * sizeof(T);
        return at;
      }
      void
      write(std::ostream &out) const
      {
        out << "  <AppendedData encoding=\"raw\">\n   _";
        for (const auto &[data, bytes] : blocks)
          {
            const std::uint64_t n = bytes;
            out.write(reinterpret_cast<const char *>(&n), sizeof(n));
            out.write(static_cast<const char *>(data),
                      static_cast<std::streamsize>(bytes));
          }
        out << "\n  </AppendedData>\n";
      }

    private:
      std::vector<std::pair<const void *, std::uint64_t>> blocks;
      std::uint64_t                                       size = 0;
    };

    template <class T>
    void
    data_array(std::ostream         &out,
               const std::string    &name,
               const unsigned int    n_components,
               const std::vector<T> &values,
               Appended             &appended)
    {
      out << "        <DataArray type=\"" << vtk_type<T>() << "\"";
      if (!name.empty())
        out << " Name=\"" << name << "\"";
      if (n_components > 1)
        out << " NumberOfComponents=\"" << n_components << "\"";
      out << " format=\"appended\" offset=\"" << appended.add(values)
          << "\"/>\n";
    }

    const char *const header =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n";
  } // namespace

  VtuPiece::VtuPiece(const lattice::Lattice &lattice, const lattice::Vector &u)
  {
    make<lattice::Vector>(lattice, u, nullptr);
  }

  VtuPiece::VtuPiece(const lattice::Lattice           &lattice,
                     const lattice::DistributedVector &u,
                     const lattice::DistributedVector *v)
  {
    make(lattice, u, v);
  }

  template <class VectorType>
  void
  VtuPiece::make(const lattice::Lattice &lattice,
                 const VectorType       &u,
                 const VectorType       *v)
  {
    const auto         &a           = lattice.arrays();
    const auto         &layout      = lattice.layout();
    const unsigned int  n_particles = layout.n_nodes();
    const std::uint64_t n_flat      = a.n_cells();
    if (4 * n_flat > std::uint64_t(std::numeric_limits<std::int32_t>::max()))
      throw std::runtime_error(
        "a VTU piece of " + std::to_string(n_flat) +
        " cells is beyond its 32-bit offsets: use Output/Format = hdf5");

    // the particles the owned cells use, numbered in particle order
    std::vector<std::int32_t> point_of(n_particles, -1);
    for (std::uint64_t k = 0; k < 4 * n_flat; ++k)
      point_of[a.cell_nodes[k]] = 0;
    std::vector<unsigned int> particle;
    for (unsigned int p = 0; p < n_particles; ++p)
      if (point_of[p] == 0)
        {
          point_of[p] = static_cast<std::int32_t>(particle.size());
          particle.push_back(p);
        }

    points.resize(3 * particle.size());
    for (std::size_t k = 0; k < particle.size(); ++k)
      for (unsigned int c = 0; c < 3; ++c)
        points[3 * k + c] = static_cast<float>(a.X[3 * particle[k] + c]);
    connectivity.resize(4 * n_flat);
    offsets.resize(n_flat);
    types.assign(n_flat, vtk_tetra);
    for (std::uint64_t c = 0; c < n_flat; ++c)
      {
        const auto v = positively_oriented(a.X, &a.cell_nodes[4 * c]);
        for (unsigned int j = 0; j < 4; ++j)
          connectivity[4 * c + j] = point_of[v[j]];
        offsets[c] = static_cast<std::int32_t>(4 * (c + 1));
      }

    const auto node_field = [&](const std::string &name, const VectorType &w) {
      Array f{name, 3, std::vector<float>(3 * particle.size())};
      for (std::size_t k = 0; k < particle.size(); ++k)
        for (unsigned int c = 0; c < 3; ++c)
          f.values[3 * k + c] =
            static_cast<float>(dof_value(w, layout, 3 * particle[k] + c));
      point_data.push_back(std::move(f));
    };
    node_field("displacement", u);
    if (v != nullptr)
      node_field("velocity", *v);

    std::vector<double> x;
    lattice.positions(u, x);
    const auto  fields = lattice::cell_fields(lattice, x);
    const auto  values = NodeFieldOutput::cell_field_values(fields);
    const auto &names  = NodeFieldOutput::cell_field_names();
    const auto &active = lattice.cell_active_index();
    for (unsigned int f = 0; f < names.size(); ++f)
      {
        Array field{names[f], 1, std::vector<float>(n_flat)};
        for (std::uint64_t c = 0; c < n_flat; ++c)
          field.values[c] = (*values[f])[active[c]];
        cell_data.push_back(std::move(field));
      }
  }

  void
  VtuPiece::write(std::ostream &out) const
  {
    char head[256];
    std::snprintf(head, sizeof(head), header, "UnstructuredGrid");
    Appended appended;
    out << head << "  <UnstructuredGrid>\n"
        << "    <Piece NumberOfPoints=\"" << n_points() << "\" NumberOfCells=\""
        << n_cells() << "\">\n"
        << "      <PointData>\n";
    for (const auto &f : point_data)
      data_array(out, f.name, f.n_components, f.values, appended);
    out << "      </PointData>\n      <CellData>\n";
    for (const auto &f : cell_data)
      data_array(out, f.name, f.n_components, f.values, appended);
    out << "      </CellData>\n      <Points>\n";
    data_array(out, "", 3, points, appended);
    out << "      </Points>\n      <Cells>\n";
    data_array(out, "connectivity", 1, connectivity, appended);
    data_array(out, "offsets", 1, offsets, appended);
    data_array(out, "types", 1, types, appended);
    out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
    appended.write(out);
    out << "</VTKFile>\n";
  }

  void
  VtuPiece::write_record(std::ostream                   &out,
                         const std::vector<std::string> &pieces) const
  {
    char head[256];
    std::snprintf(head, sizeof(head), header, "PUnstructuredGrid");
    const auto arrays = [&](const std::vector<Array> &fields) {
      for (const auto &f : fields)
        {
          out << "      <PDataArray type=\"Float32\" Name=\"" << f.name << "\"";
          if (f.n_components > 1)
            out << " NumberOfComponents=\"" << f.n_components << "\"";
          out << "/>\n";
        }
    };
    out << head << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
        << "    <PPointData>\n";
    arrays(point_data);
    out << "    </PPointData>\n    <PCellData>\n";
    arrays(cell_data);
    out << "    </PCellData>\n    <PPoints>\n"
        << "      <PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n"
        << "    </PPoints>\n";
    for (const auto &p : pieces)
      out << "    <Piece Source=\"" << p << "\"/>\n";
    out << "  </PUnstructuredGrid>\n</VTKFile>\n";
  }
} // namespace clbc::io
