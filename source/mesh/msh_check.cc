#include <clbc/mesh/msh_check.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace clbc::mesh
{
  namespace
  {
    // Text of the file for a message: printable ASCII only (a damaged file may
    // hold any bytes), at most 40 characters.
    std::string
    quoted(std::string_view s)
    {
      std::string r = "'";
      for (std::size_t i = 0; i < s.size() && i < 40; ++i)
        r += (s[i] >= 0x20 && s[i] < 0x7f) ? s[i] : '?';
      return r + (s.size() > 40 ? "...'" : "'");
    }

    std::string
    str(const long long v)
    {
      return std::to_string(v);
    }

    bool
    is_space(const char c)
    {
      return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    }

    std::uint32_t
    line_u32(const std::size_t line)
    {
      return static_cast<std::uint32_t>(
        std::min<std::size_t>(line, UINT32_MAX));
    }

    // The file line by line, blank lines skipped, each line split into tokens
    // at white space; every message names the file and the current line.
    class Scanner
    {
    public:
      Scanner(std::string_view text, const std::string &name)
        : text(text)
        , name(name)
        // lines end in LF or CR LF; a file with CR alone ends its lines in CR
        , eol(text.find('\n') == std::string_view::npos &&
                  text.find('\r') != std::string_view::npos ?
                '\r' :
                '\n')
      {}

      // Advances to the next line that is not blank; false at the end.
      bool
      next()
      {
        while (pos < text.size())
          {
            const std::size_t end = std::min(text.find(eol, pos), text.size());
            current               = text.substr(pos, end - pos);
            pos                   = end + 1;
            ++number;
            tokens.clear();
            std::size_t i = 0;
            while (i < current.size())
              {
                while (i < current.size() && is_space(current[i]))
                  ++i;
                const std::size_t b = i;
                while (i < current.size() && !is_space(current[i]))
                  ++i;
                if (i > b)
                  tokens.push_back(current.substr(b, i - b));
              }
            if (!tokens.empty())
              return true;
          }
        tokens.clear();
        current = {};
        return false;
      }

      // next(), or the message that the file ends where `expected` is due.
      void
      need(const std::string &expected)
      {
        if (!next())
          throw std::runtime_error("mesh file '" + name + "' ends after line " +
                                   str(number) + ", where " + expected +
                                   " should follow: the file is truncated");
      }

      [[noreturn]] void
      fail(const std::string &what) const
      {
        fail_at(number, what);
      }

      [[noreturn]] void
      fail_at(const std::size_t line, const std::string &what) const
      {
        throw std::runtime_error("mesh file '" + name + "', line " + str(line) +
                                 ": " + what);
      }

      [[noreturn]] void
      fail_file(const std::string &what) const
      {
        throw std::runtime_error("mesh file '" + name + "': " + what);
      }

      std::size_t
      size() const
      {
        return tokens.size();
      }

      std::string_view
      operator[](const std::size_t i) const
      {
        return tokens[i];
      }

      std::size_t
      line() const
      {
        return number;
      }

      std::string
      line_text() const
      {
        return quoted(current);
      }

      bool
      is(std::string_view marker) const
      {
        return tokens.size() == 1 && tokens[0] == marker;
      }

      bool
      is_section_marker() const
      {
        return !tokens.empty() && !tokens[0].empty() && tokens[0][0] == '$';
      }

      // The token i as an integer in [lo, hi]; `what` names it.
      long long
      integer(const std::size_t  i,
              const std::string &what,
              const long long    lo,
              const long long    hi) const
      {
        std::string_view t = plain(tokens[i]);
        long long        v = 0;
        const auto       r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec == std::errc() && r.ptr == t.data() + t.size())
          {
            if (v >= lo && v <= hi)
              return v;
            if (lo == 0 && v < 0)
              fail(what + " " + str(v) + " is negative");
            fail(what + " " + str(v) + " is out of range (" + str(lo) + " to " +
                 str(hi) + ")");
          }
        if (r.ec == std::errc::result_out_of_range &&
            r.ptr == t.data() + t.size())
          fail(what + " " + quoted(tokens[i]) + " is out of range");
        fail(what + " " + quoted(tokens[i]) + " is not an integer");
      }

      // The token i as a finite number.
      double
      real(const std::size_t i, const std::string &what) const
      {
        std::string_view t = plain(tokens[i]);
        double           v = 0.;
        const auto       r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ptr != t.data() + t.size() ||
            (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
          fail(what + " " + quoted(tokens[i]) + " is not a number");
        if (r.ec == std::errc::result_out_of_range)
          fail(what + " " + quoted(tokens[i]) +
               " is out of the range of double");
        if (!std::isfinite(v))
          fail(what + " " + quoted(tokens[i]) + " is not finite");
        return v;
      }

      // A count: an integer that deal.II's reader holds in an int, and that a
      // file of this size can hold if each entry takes at least `min_bytes`.
      std::size_t
      count(const std::size_t  i,
            const std::string &what,
            const std::size_t  min_bytes) const
      {
        const auto n = static_cast<std::size_t>(integer(i, what, 0, INT_MAX));
        if (n > text.size() / min_bytes)
          fail(what + " " + str(n) + " cannot be right: a file of " +
               str(text.size()) + " bytes has room for at most " +
               str(text.size() / min_bytes) +
               " (the count is damaged, or the file truncated)");
        return n;
      }

      void
      expect_size(const std::size_t n, const std::string &what) const
      {
        if (tokens.size() != n)
          fail("expected " + what + " (" + str(n) + " number" +
               (n == 1 ? "" : "s") + "), found " + str(tokens.size()) + ": " +
               line_text());
      }

      std::string_view current;

    private:
      // A leading '+' (which C++ streams accept) removed.
      static std::string_view
      plain(std::string_view t)
      {
        if (t.size() > 1 && t[0] == '+' && t[1] != '+' && t[1] != '-')
          t.remove_prefix(1);
        return t;
      }

      std::string_view              text;
      const std::string            &name;
      const char                    eol;
      std::size_t                   pos    = 0;
      std::size_t                   number = 0;
      std::vector<std::string_view> tokens;
    };

    // Nodes and dimension of the Gmsh element types clbc reads; for the
    // others what they are and why they are refused.
    bool
    readable_type(const long long type,
                  unsigned int   &n_nodes,
                  int            &dim,
                  std::string    &name,
                  std::string    &refusal)
    {
      switch (type)
        {
          case 15:
            n_nodes = 1, dim = 0, name = "point";
            return true;
          case 1:
            n_nodes = 2, dim = 1, name = "line";
            return true;
          case 2:
            n_nodes = 3, dim = 2, name = "triangle";
            return true;
          case 4:
            n_nodes = 4, dim = 3, name = "tetrahedron";
            return true;
          case 3:
            refusal = "a Quadrangle (Gmsh element type 3): a mesh of "
                      "tetrahedra has triangular faces only";
            return false;
          case 5:
          case 6:
          case 7:
            refusal = std::string("a ") +
                      (type == 5 ? "Hexahedron" :
                       type == 6 ? "Prism" :
                                   "Pyramid") +
                      " (Gmsh element type " + str(type) +
                      "): only tetrahedral unit cells are supported so far";
            return false;
          default:
            if ((type >= 8 && type <= 14) || (type >= 16 && type <= 19))
              refusal = "a second-order element (Gmsh element type " +
                        str(type) +
                        "): deal.II reads linear elements only (mesh with "
                        "Mesh.ElementOrder = 1)";
            else if (type >= 20 && type <= 140)
              refusal = "of Gmsh element type " + str(type) +
                        ", a higher-order or special element: deal.II reads "
                        "linear elements only (mesh with Mesh.ElementOrder = "
                        "1)";
            else
              refusal =
                "of Gmsh element type " + str(type) + ", which does not exist";
            return false;
        }
    }

    struct Tet
    {
      std::array<int, 4> n;
      std::uint32_t      line;
    };

    struct Tri
    {
      std::array<int, 3> n;
      std::uint32_t      line;
      int                physical;
    };

    struct Face
    {
      std::array<int, 3> n;
      std::uint32_t      line;
    };

    class Checker
    {
    public:
      Checker(std::string_view   text,
              const std::string &name,
              MshEntries        *e,
              const bool         part)
        : s(text, name)
        , size(text.size())
        , part(part)
        , entries(e)
      {}

      MshContents
      run()
      {
        if (!s.next())
          s.fail_file("the file is empty (or blank)");
        header();
        s.need("a section ($PhysicalNames, $Entities or $Nodes)");
        if (s.is("$PhysicalNames"))
          {
            physical_names();
            s.need("a section ($Entities or $Nodes)");
          }
        if (s.is("$Entities"))
          {
            if (!v4)
              s.fail("$Entities in a version " + out.version +
                     " file (entities belong to format 4)");
            entities();
            s.need("the $Nodes section");
          }
        if (s.is("$PartitionedEntities"))
          {
            if (!part)
              s.fail("a partitioned mesh ($PartitionedEntities): save the "
                     "whole mesh unpartitioned, or one file per part (gmsh "
                     "-part N -part_split) and name them with a * for the "
                     "part number in Mesh/Input file");
            partitioned_entities();
            s.need("the $Nodes section");
          }
        if (!s.is("$Nodes"))
          {
            if (s.is_section_marker() && s.size() == 1)
              s.fail("section " + quoted(s[0]) +
                     " before $Nodes: deal.II's reader accepts only "
                     "$PhysicalNames" +
                     std::string(v4 ? " and $Entities" : "") +
                     " there (move it after $EndElements or remove it)");
            s.fail("expected $Nodes, found " + s.line_text());
          }
        if (v4)
          nodes_v4();
        else
          nodes_v2();
        if (entries)
          {
            entries->node_tags.reserve(nodes.size());
            for (const auto &n : nodes)
              entries->node_tags.push_back(n.first);
          }
        index_nodes();
        s.need("the $Elements section");
        if (!s.is("$Elements"))
          s.fail("expected $Elements after $EndNodes, found " + s.line_text());
        if (v4)
          elements_v4();
        else
          elements_v2();
        trailing_sections();
        topology();
        if (entries)
          for (std::size_t i = 0; i < tris.size(); ++i)
            if (i == 0 || tris[i].n != tris[i - 1].n)
              {
                entries->triangles.push_back(tris[i].n);
                entries->triangle_physical.push_back(tris[i].physical);
              }
        return out;
      }

    private:
      void
      header()
      {
        if (s.is("$NOD") || s.is("$NOE"))
          s.fail("msh format version 1 is not supported: save the mesh in "
                 "ASCII msh format 4.1 or 2.2 (gmsh -0 FILE -format msh41 -o "
                 "NEW.msh)");
        if (!s.is("$MeshFormat"))
          s.fail("expected $MeshFormat, found " + s.line_text() +
                 ": not a Gmsh .msh file, or one damaged at its start");
        s.need("the format line 'version file-type data-size'");
        // binary first: the rest of a binary file is no text
        if (s.size() >= 2 && s[1] == "1")
          s.fail("binary .msh is not supported; save as ASCII (Gmsh: "
                 "Mesh.Binary = 0, or gmsh -0 FILE -format msh41 -o NEW.msh)");
        s.expect_size(3, "the format line 'version file-type data-size'");
        const double version = s.real(0, "the format version");
        out.version          = std::string(s[0]);
        s.integer(1, "the file type (0 for ASCII)", 0, 0);
        s.integer(2, "the data size", 8, 8);
        if (version == 4.1 || version == 4.)
          v4 = true, v40 = version == 4.;
        else if (!(version == 2. || version == 2.1 || version == 2.2))
          s.fail("msh format version " + out.version +
                 " is not supported: save the mesh in ASCII msh format 4.1 "
                 "or 2.2 (gmsh -0 FILE -format msh41 -o NEW.msh)");
        s.need("$EndMeshFormat");
        if (!s.is("$EndMeshFormat"))
          s.fail("expected $EndMeshFormat, found " + s.line_text());
      }

      void
      physical_names()
      {
        s.need("the number of physical names");
        s.expect_size(1, "the number of physical names");
        const std::size_t n = s.count(0, "the number of physical names", 7);
        const std::size_t announced = s.line();
        for (std::size_t i = 0; i < n; ++i)
          {
            s.need("physical name " + str(i + 1) + " of " + str(n));
            if (s.is_section_marker())
              s.fail("line " + str(announced) + " announces " + str(n) +
                     " physical names, but only " + str(i) + " precede " +
                     s.line_text());
            if (s.size() < 3)
              s.fail("expected a physical name 'dimension tag \"name\"', "
                     "found " +
                     s.line_text());
            s.integer(0, "the dimension", 0, 3);
            s.integer(1, "the physical tag", 0, INT_MAX);
            std::string_view rest =
              s.current.substr(s[2].data() - s.current.data());
            while (!rest.empty() && is_space(rest.back()))
              rest.remove_suffix(1);
            if (rest.size() < 2 || rest.front() != '"' || rest.back() != '"')
              s.fail("expected a physical name in double quotes, found " +
                     quoted(rest));
            if (rest.find("$EndPhysicalNames") != std::string_view::npos)
              s.fail("a physical name holds '$EndPhysicalNames'");
          }
        s.need("$EndPhysicalNames");
        if (!s.is("$EndPhysicalNames"))
          s.fail("expected $EndPhysicalNames after the " + str(n) +
                 " names announced at line " + str(announced) + ", found " +
                 s.line_text());
      }

      static constexpr const char *kind[] = {"point",
                                             "curve",
                                             "surface",
                                             "volume"};

      // The line 'numPoints numCurves numSurfaces numVolumes' of $Entities
      // and $PartitionedEntities, each count plausible; returns their sum.
      std::size_t
      entity_counts(std::array<std::size_t, 4> &n)
      {
        s.need("the entity counts");
        s.expect_size(4, "'numPoints numCurves numSurfaces numVolumes'");
        std::size_t total = 0;
        for (unsigned int d = 0; d < 4; ++d)
          total += n[d] =
            s.count(d, std::string("the number of ") + kind[d] + "s", 10);
        if (total > size / 10)
          s.fail("the " + str(total) +
                 " entities announced cannot be right: a file of " + str(size) +
                 " bytes has room for at most " + str(size / 10) +
                 " (a count is damaged, or the file truncated)");
        return total;
      }

      void
      entities()
      {
        static const char *bounded[] = {"", "points", "curves", "surfaces"};
        std::array<std::size_t, 4> n;
        const std::size_t          total     = entity_counts(n);
        const std::size_t          announced = s.line();
        have_entities               = true;
        for (unsigned int d = 0; d < 4; ++d)
          for (std::size_t i = 0; i < n[d]; ++i)
            {
              s.need(std::string(kind[d]) + " entity " + str(i + 1) + " of " +
                     str(n[d]));
              if (s.is_section_marker())
                s.fail("line " + str(announced) + " announces " + str(n[d]) +
                       " " + kind[d] + " entities, but only " + str(i) +
                       " precede " + s.line_text());
              // tag, a point (points in 4.1) or a bounding box
              const std::size_t nb = d == 0 && !v40 ? 4 : 7;
              if (s.size() < nb + 1 + (d > 0))
                s.fail(std::string("expected a ") + kind[d] + " entity 'tag " +
                       (nb == 4 ? "x y z" : "minX minY minZ maxX maxY maxZ") +
                       " numPhysicalTags physicalTags..." +
                       (d == 0 ? "" : " numBounding... tags...") + "', found " +
                       s.line_text());
              const int tag = s.integer(0, "the entity tag", 1, INT_MAX);
              for (std::size_t k = 1; k < nb; ++k)
                s.real(k, "a coordinate of the entity");
              const std::size_t np =
                s.integer(nb, "the number of physical tags", 0, s.size());
              std::size_t expected = nb + 1 + np, n_bounding = 0;
              if (d > 0)
                {
                  if (s.size() < expected + 1)
                    s.fail(std::string("expected a ") + kind[d] +
                           " entity with " + str(np) +
                           " physical tags and the number of bounding " +
                           bounded[d] + ", found " + str(s.size()) +
                           " numbers: " + s.line_text());
                  n_bounding =
                    s.integer(expected,
                              std::string("the number of bounding ") +
                                bounded[d],
                              0,
                              s.size());
                  expected += 1 + n_bounding;
                }
              if (s.size() != expected)
                s.fail(
                  std::string("expected ") + str(expected) + " numbers for a " +
                  kind[d] + " entity with " + str(np) + " physical tags" +
                  (d > 0 ?
                     " and " + str(n_bounding) + " bounding " + bounded[d] :
                     std::string()) +
                  ", found " + str(s.size()) + ": " + s.line_text());
              int physical = 0;
              for (std::size_t k = 0; k < np; ++k)
                physical =
                  s.integer(nb + 1 + k, "the physical tag", 0, INT_MAX);
              if (np > 1)
                s.fail(std::string("the ") + kind[d] + " entity " + str(tag) +
                       " belongs to " + str(np) +
                       " physical groups: deal.II's reader takes one "
                       "physical tag per entity (put each entity into one "
                       "physical group)");
              for (std::size_t k = nb + 2 + np; k < expected; ++k)
                s.integer(k, "a bounding entity tag", -INT_MAX, INT_MAX);
              if (!entity_physical[d].emplace(tag, physical).second)
                s.fail(std::string("the ") + kind[d] + " entity " + str(tag) +
                       " is declared twice");
            }
        s.need("$EndEntities");
        if (!s.is("$EndEntities"))
          s.fail("expected $EndEntities after the " + str(total) +
                 " entities announced at line " + str(announced) + ", found " +
                 s.line_text());
      }

      // $PartitionedEntities of a part file (gmsh -part N -part_split):
      // 'numPartitions', 'numGhostEntities' (ghost entity lines), the four
      // counts, then per entity 'tag parentDim parentTag numPartitions
      // partitionTags... point or box numPhysicalTags physicalTags...
      // [numBounding tags...]'.
      void
      partitioned_entities()
      {
        if (!v4 || v40)
          s.fail("$PartitionedEntities in a version " + out.version +
                 " file: a part file must be format 4.1");
        s.need("the number of partitions");
        s.expect_size(1, "the number of partitions");
        out.n_partitions = s.integer(0, "the number of partitions", 1, INT_MAX);
        s.need("the number of ghost entities");
        s.expect_size(1, "the number of ghost entities");
        if (s.integer(0, "the number of ghost entities", 0, INT_MAX) != 0)
          s.fail("the part has ghost cells (gmsh -part_ghosts): split the "
                 "mesh without them (clbc finds each part's neighbours "
                 "itself)");
        std::array<std::size_t, 4> n;
        const std::size_t          total     = entity_counts(n);
        const std::size_t          announced = s.line();
        have_entities                        = true;
        for (unsigned int d = 0; d < 4; ++d)
          for (std::size_t i = 0; i < n[d]; ++i)
            {
              s.need(std::string("partitioned ") + kind[d] + " entity " +
                     str(i + 1) + " of " + str(n[d]));
              if (s.is_section_marker())
                s.fail("line " + str(announced) + " announces " + str(n[d]) +
                       " partitioned " + kind[d] + " entities, but only " +
                       str(i) + " precede " + s.line_text());
              if (s.size() < 5)
                s.fail(std::string("expected a partitioned ") + kind[d] +
                       " entity 'tag parentDim parentTag numPartitions "
                       "partitionTags...', found " +
                       s.line_text());
              PartEntity  e;
              const int   tag = s.integer(0, "the entity tag", 1, INT_MAX);
              e.parent_dim    = s.integer(1, "the parent dimension", -1, 3);
              s.integer(2, "the parent tag", -INT_MAX, INT_MAX);
              const std::size_t np =
                s.integer(3, "the number of partitions", 1, s.size());
              std::size_t k = 4;
              if (s.size() < k + np)
                s.fail("expected " + str(np) + " partition tags, found " +
                       s.line_text());
              for (std::size_t j = 0; j < np; ++j, ++k)
                e.partitions.push_back(s.integer(
                  k, "a partition tag", 1, static_cast<long long>(out.n_partitions)));
              const std::size_t nb = d == 0 ? 3 : 6; // a point or a box
              if (s.size() < k + nb + 1)
                s.fail(std::string("expected the ") +
                       (d == 0 ? "point" : "bounding box") +
                       " and the number of physical tags, found " +
                       s.line_text());
              for (std::size_t j = 0; j < nb; ++j, ++k)
                s.real(k, "a coordinate of the entity");
              const std::size_t n_phys =
                s.integer(k, "the number of physical tags", 0, s.size());
              ++k;
              if (s.size() < k + n_phys + (d > 0))
                s.fail("expected " + str(n_phys) + " physical tags" +
                       (d > 0 ? std::string(" and the number of bounding "
                                            "entities") :
                                std::string()) +
                       ", found " + s.line_text());
              if (n_phys > 1)
                s.fail(std::string("the partitioned ") + kind[d] + " entity " +
                       str(tag) + " belongs to " + str(n_phys) +
                       " physical groups: deal.II's reader takes one "
                       "physical tag per entity");
              for (std::size_t j = 0; j < n_phys; ++j, ++k)
                e.physical = s.integer(k, "the physical tag", 0, INT_MAX);
              if (d > 0)
                {
                  const std::size_t n_bounding =
                    s.integer(k, "the number of bounding entities", 0, s.size());
                  ++k;
                  for (std::size_t j = 0; j < n_bounding; ++j, ++k)
                    s.integer(k, "a bounding entity tag", -INT_MAX, INT_MAX);
                }
              if (s.size() != k)
                s.fail(std::string("expected ") + str(k) +
                       " numbers for this partitioned " + kind[d] +
                       " entity, found " + str(s.size()) + ": " +
                       s.line_text());
              if (!part_entity[d].emplace(tag, std::move(e)).second)
                s.fail(std::string("the partitioned ") + kind[d] + " entity " +
                       str(tag) + " is declared twice");
            }
        s.need("$EndPartitionedEntities");
        if (!s.is("$EndPartitionedEntities"))
          s.fail("expected $EndPartitionedEntities after the " + str(total) +
                 " entities announced at line " + str(announced) +
                 ", found " + s.line_text());
      }

      // The physical tag of an entity (0 if it has none, as deal.II takes it).
      int
      physical_of(const int dim, const int tag) const
      {
        if (!have_entities)
          return 0;
        if (out.n_partitions > 0)
          {
            const auto e = part_entity[dim].find(tag);
            if (e != part_entity[dim].end())
              return e->second.physical;
          }
        const auto e = entity_physical[dim].find(tag);
        if (e == entity_physical[dim].end())
          s.fail("the block belongs to entity " + str(tag) + " of dimension " +
                 str(dim) + ", which $Entities does not declare");
        return e->second;
      }

      void
      node_coordinates(const std::size_t first)
      {
        std::array<double, 3> x;
        for (std::size_t k = 0; k < 3; ++k)
          x[k] = s.real(first + k, "the coordinate");
        if (entries)
          entries->coordinates.push_back(x);
      }

      void
      nodes_v2()
      {
        s.need("the number of nodes");
        s.expect_size(1, "the number of nodes");
        const std::size_t n         = s.count(0, "the number of nodes", 8);
        const std::size_t announced = s.line();
        nodes.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
          {
            s.need("node " + str(i + 1) + " of the " + str(n) +
                   " announced at line " + str(announced));
            if (s.is_section_marker())
              s.fail("line " + str(announced) + " announces " + str(n) +
                     " nodes, but only " + str(i) + " precede " +
                     s.line_text());
            s.expect_size(4, "a node 'tag x y z'");
            const int tag = s.integer(0, "the node tag", 1, INT_MAX);
            node_coordinates(1);
            nodes.emplace_back(tag, line_u32(s.line()));
          }
        s.need("$EndNodes");
        if (!s.is("$EndNodes"))
          s.fail("expected $EndNodes after the " + str(n) +
                 " nodes announced at line " + str(announced) + ", found " +
                 s.line_text());
      }

      void
      nodes_v4()
      {
        s.need("the $Nodes header");
        if (v40)
          s.expect_size(2, "the $Nodes header 'numEntityBlocks numNodes'");
        else
          s.expect_size(4,
                        "the $Nodes header 'numEntityBlocks numNodes "
                        "minNodeTag maxNodeTag'");
        const std::size_t n_blocks = s.count(0, "the number of node blocks", 8);
        const std::size_t n        = s.count(1, "the number of nodes", 8);
        const long long   min_tag =
          v40 ? 1 : s.integer(2, "minNodeTag", 0, INT_MAX);
        const long long max_tag =
          v40 ? INT_MAX : s.integer(3, "maxNodeTag", 0, INT_MAX);
        if (n > 0 && (min_tag < 1 || min_tag > max_tag))
          s.fail("minNodeTag " + str(min_tag) + " and maxNodeTag " +
                 str(max_tag) + " do not bound positive node tags");
        const std::size_t announced = s.line();
        nodes.reserve(n);
        for (std::size_t b = 0; b < n_blocks; ++b)
          {
            s.need("node block " + str(b + 1) + " of the " + str(n_blocks) +
                   " announced at line " + str(announced));
            if (s.is_section_marker())
              s.fail("line " + str(announced) + " announces " + str(n_blocks) +
                     " node blocks, but only " + str(b) + " precede " +
                     s.line_text());
            s.expect_size(4,
                          v40 ? "a node block header 'entityTag entityDim "
                                "parametric numNodesInBlock'" :
                                "a node block header 'entityDim entityTag "
                                "parametric numNodesInBlock'");
            const int dim = s.integer(v40, "the entity dimension", 0, 3);
            physical_of(dim,
                        s.integer(!v40, "the entity tag", INT_MIN, INT_MAX));
            if (s.integer(2, "the parametric flag", 0, 1) == 1)
              s.fail("the node block has parametric coordinates, which "
                     "deal.II's reader misreads: save the mesh without "
                     "them (Mesh.SaveParametric = 0)");
            const std::size_t left = n - nodes.size();
            const std::size_t m =
              s.integer(3, "the number of nodes in the block", 0, INT_MAX);
            if (m > left)
              s.fail("the block announces " + str(m) + " nodes, more than " +
                     "the " + str(left) + " left of the " + str(n) +
                     " announced at line " + str(announced));
            const std::size_t block = s.line();
            if (v40) // "tag x y z" lines
              {
                for (std::size_t k = 0; k < m; ++k)
                  {
                    s.need("node " + str(k + 1) + " of the " + str(m) +
                           " of the block at line " + str(block));
                    if (s.is_section_marker())
                      s.fail("the block at line " + str(block) + " announces " +
                             str(m) + " nodes, but only " + str(k) +
                             " precede " + s.line_text());
                    s.expect_size(4, "a node 'tag x y z'");
                    const int tag = s.integer(0, "the node tag", 1, INT_MAX);
                    node_coordinates(1);
                    nodes.emplace_back(tag, line_u32(s.line()));
                  }
                continue;
              }
            for (std::size_t k = 0; k < m; ++k)
              {
                s.need("node tag " + str(k + 1) + " of the " + str(m) +
                       " of the block at line " + str(block));
                if (s.is_section_marker())
                  s.fail("the block at line " + str(block) + " announces " +
                         str(m) + " nodes, but only " + str(k) +
                         " tags precede " + s.line_text());
                s.expect_size(1, "a node tag");
                const long long tag = s.integer(0, "the node tag", 1, INT_MAX);
                if (tag < min_tag || tag > max_tag)
                  s.fail("the node tag " + str(tag) +
                         " is outside minNodeTag " + str(min_tag) +
                         " to maxNodeTag " + str(max_tag) + " of line " +
                         str(announced));
                nodes.emplace_back(tag, line_u32(s.line()));
              }
            for (std::size_t k = 0; k < m; ++k)
              {
                s.need("the coordinates of node " + str(k + 1) + " of the " +
                       str(m) + " of the block at line " + str(block));
                if (s.is_section_marker())
                  s.fail("the block at line " + str(block) + " announces " +
                         str(m) + " nodes, but only " + str(k) +
                         " coordinate lines precede " + s.line_text());
                s.expect_size(3, "node coordinates 'x y z'");
                node_coordinates(0);
              }
          }
        s.need("$EndNodes");
        if (nodes.size() != n)
          s.fail("the " + str(n_blocks) + " node blocks hold " +
                 str(nodes.size()) + " nodes, but line " + str(announced) +
                 " announces " + str(n));
        if (!s.is("$EndNodes"))
          s.fail("expected $EndNodes after the " + str(n_blocks) +
                 " node blocks announced at line " + str(announced) +
                 ", found " + s.line_text());
      }

      // Node tags unique; a look-up table (dense for the usual consecutive
      // tags, else sorted).
      void
      index_nodes()
      {
        out.n_nodes = nodes.size();
        int max_tag = 0;
        for (const auto &n : nodes)
          max_tag = std::max(max_tag, n.first);
        if (static_cast<std::size_t>(max_tag) <= 2 * nodes.size() + 1024)
          {
            dense.assign(static_cast<std::size_t>(max_tag) + 1, 0);
            for (const auto &n : nodes)
              {
                if (dense[n.first] != 0)
                  s.fail_at(n.second,
                            "node tag " + str(n.first) +
                              " appears twice (also at line " +
                              str(dense[n.first]) + ")");
                dense[n.first] = std::max<std::uint32_t>(n.second, 1);
              }
            nodes.clear();
            nodes.shrink_to_fit();
          }
        else
          {
            std::sort(nodes.begin(), nodes.end());
            for (std::size_t i = 1; i < nodes.size(); ++i)
              if (nodes[i].first == nodes[i - 1].first)
                s.fail_at(
                  std::max(nodes[i].second, nodes[i - 1].second),
                  "node tag " + str(nodes[i].first) +
                    " appears twice (also at line " +
                    str(std::min(nodes[i].second, nodes[i - 1].second)) + ")");
            sparse = true;
          }
      }

      bool
      has_node(const int tag) const
      {
        if (!sparse)
          return static_cast<std::size_t>(tag) < dense.size() &&
                 dense[tag] != 0;
        const auto i = std::lower_bound(nodes.begin(),
                                        nodes.end(),
                                        std::make_pair(tag, std::uint32_t(0)));
        return i != nodes.end() && i->first == tag;
      }

      // The nodes of an element from token `first` on: existing and distinct.
      template <std::size_t N>
      std::array<int, N>
      element_nodes(const std::size_t first, const long long element) const
      {
        std::array<int, N> v;
        for (std::size_t k = 0; k < N; ++k)
          {
            v[k] = s.integer(first + k, "the node tag", 1, INT_MAX);
            if (!has_node(v[k]))
              s.fail("element " + str(element) + " refers to node " +
                     str(v[k]) + ", which the $Nodes section does not hold");
            for (std::size_t j = 0; j < k; ++j)
              if (v[j] == v[k])
                s.fail("element " + str(element) + " lists node " + str(v[k]) +
                       " twice");
          }
        return v;
      }

      void
      element(const unsigned int n_nodes,
              const std::size_t  first,
              const long long    tag,
              const int          physical)
      {
        switch (n_nodes)
          {
            case 4:
              tets.push_back(
                {element_nodes<4>(first, tag), line_u32(s.line())});
              if (entries)
                {
                  entries->tetrahedra.push_back(tets.back().n);
                  entries->tetrahedron_physical.push_back(physical);
                  entries->tetrahedron_tags.push_back(tag);
                }
              break;
            case 3:
              tris.push_back(
                {element_nodes<3>(first, tag), line_u32(s.line()), physical});
              break;
            case 2:
              element_nodes<2>(first, tag);
              ++out.n_other;
              break;
            default:
              element_nodes<1>(first, tag);
              ++out.n_other;
          }
      }

      void
      elements_v2()
      {
        s.need("the number of elements");
        s.expect_size(1, "the number of elements");
        const std::size_t n         = s.count(0, "the number of elements", 8);
        const std::size_t announced = s.line();
        for (std::size_t i = 0; i < n; ++i)
          {
            s.need("element " + str(i + 1) + " of the " + str(n) +
                   " announced at line " + str(announced));
            if (s.is_section_marker())
              s.fail("line " + str(announced) + " announces " + str(n) +
                     " elements, but only " + str(i) + " precede " +
                     s.line_text());
            if (s.size() < 3)
              s.fail("expected an element 'tag type numTags tags... "
                     "nodes...', found " +
                     s.line_text());
            const long long tag = s.integer(0, "the element tag", 1, LLONG_MAX);
            unsigned int    n_nodes;
            int             dim;
            std::string     name, why;
            if (!readable_type(
                  s.integer(1, "the element type", LLONG_MIN, LLONG_MAX),
                  n_nodes,
                  dim,
                  name,
                  why))
              s.fail("element " + str(tag) + " is " + why);
            const std::size_t n_tags =
              s.integer(2, "the number of tags", 0, s.size());
            if (s.size() != 3 + n_tags + n_nodes)
              s.fail("element " + str(tag) + ", a " + name + " with " +
                     str(n_tags) + " tags, needs " + str(3 + n_tags + n_nodes) +
                     " numbers 'tag type numTags tags... nodes...', found " +
                     str(s.size()) + ": " + s.line_text());
            const int physical =
              n_tags > 0 ? s.integer(3, "the physical tag", 0, INT_MAX) : 0;
            for (std::size_t k = 4; k < 3 + n_tags; ++k)
              s.integer(k, "a tag", INT_MIN, INT_MAX);
            element(n_nodes, 3 + n_tags, tag, physical);
          }
        s.need("$EndElements");
        if (!s.is("$EndElements"))
          s.fail("expected $EndElements after the " + str(n) +
                 " elements announced at line " + str(announced) + ", found " +
                 s.line_text());
      }

      void
      elements_v4()
      {
        s.need("the $Elements header");
        if (v40)
          s.expect_size(2,
                        "the $Elements header 'numEntityBlocks numElements'");
        else
          s.expect_size(4,
                        "the $Elements header 'numEntityBlocks numElements "
                        "minElementTag maxElementTag'");
        const std::size_t n_blocks =
          s.count(0, "the number of element blocks", 8);
        const std::size_t n = s.count(1, "the number of elements", 4);
        const long long   min_tag =
          v40 ? 1 : s.integer(2, "minElementTag", 0, LLONG_MAX);
        const long long max_tag =
          v40 ? LLONG_MAX : s.integer(3, "maxElementTag", 0, LLONG_MAX);
        if (n > 0 && (min_tag < 1 || min_tag > max_tag))
          s.fail("minElementTag " + str(min_tag) + " and maxElementTag " +
                 str(max_tag) + " do not bound positive element tags");
        const std::size_t announced = s.line();
        std::size_t       total     = 0;
        for (std::size_t b = 0; b < n_blocks; ++b)
          {
            s.need("element block " + str(b + 1) + " of the " + str(n_blocks) +
                   " announced at line " + str(announced));
            if (s.is_section_marker())
              s.fail("line " + str(announced) + " announces " + str(n_blocks) +
                     " element blocks, but only " + str(b) + " precede " +
                     s.line_text());
            s.expect_size(4,
                          v40 ? "an element block header 'entityTag "
                                "entityDim elementType numElementsInBlock'" :
                                "an element block header 'entityDim "
                                "entityTag elementType numElementsInBlock'");
            const int dim = s.integer(v40, "the entity dimension", 0, 3);
            const int entity =
              s.integer(!v40, "the entity tag", INT_MIN, INT_MAX);
            unsigned int n_nodes;
            int          type_dim;
            std::string  name, why;
            if (!readable_type(
                  s.integer(2, "the element type", LLONG_MIN, LLONG_MAX),
                  n_nodes,
                  type_dim,
                  name,
                  why))
              s.fail("the elements of this block are each " + why);
            if (type_dim != dim)
              s.fail("the block's entity has dimension " + str(dim) +
                     ", its elements (" +
                     (type_dim == 3 ? std::string("tetrahedra") : name + "s") +
                     ") have dimension " + str(type_dim));
            const int physical = physical_of(dim, entity);
            // in a part file: the part of the tetrahedra, and the triangles
            // of the boundaries between parts left out (interior faces)
            bool skip = false;
            if (out.n_partitions > 0)
              {
                const auto e = part_entity[dim].find(entity);
                if (e == part_entity[dim].end())
                  s.fail("the block belongs to entity " + str(entity) +
                         " of dimension " + str(dim) +
                         ", which $PartitionedEntities does not declare");
                if (dim == 3)
                  {
                    if (e->second.partitions.size() != 1 ||
                        (out.partition != 0 &&
                         static_cast<int>(out.partition) !=
                           e->second.partitions[0]))
                      s.fail("the tetrahedra of this file belong to more "
                             "than one part: split the mesh into one file "
                             "per part (gmsh -part N -part_split)");
                    out.partition = e->second.partitions[0];
                  }
                skip = dim == 2 && e->second.parent_dim == 3;
              }
            const std::size_t left = n - total;
            const std::size_t m =
              s.integer(3, "the number of elements in the block", 0, INT_MAX);
            if (m > left)
              s.fail("the block announces " + str(m) +
                     " elements, more than the " + str(left) + " left of the " +
                     str(n) + " announced at line " + str(announced));
            const std::size_t block = s.line();
            for (std::size_t k = 0; k < m; ++k)
              {
                s.need(name + " " + str(k + 1) + " of the " + str(m) +
                       " of the block at line " + str(block));
                if (s.is_section_marker())
                  s.fail("the block at line " + str(block) + " announces " +
                         str(m) + " elements, but only " + str(k) +
                         " precede " + s.line_text());
                s.expect_size(1 + n_nodes, "a " + name + " 'tag nodes...'");
                const long long tag =
                  s.integer(0, "the element tag", 1, LLONG_MAX);
                if (tag < min_tag || tag > max_tag)
                  s.fail("the element tag " + str(tag) +
                         " is outside minElementTag " + str(min_tag) +
                         " to maxElementTag " + str(max_tag) + " of line " +
                         str(announced));
                if (skip)
                  element_nodes<3>(1, tag), ++out.n_other;
                else
                  element(n_nodes, 1, tag, physical);
              }
            total += m;
          }
        s.need("$EndElements");
        if (total != n)
          s.fail("the " + str(n_blocks) + " element blocks hold " + str(total) +
                 " elements, but line " + str(announced) + " announces " +
                 str(n));
        if (!s.is("$EndElements"))
          s.fail("expected $EndElements after the " + str(n_blocks) +
                 " element blocks announced at line " + str(announced) +
                 ", found " + s.line_text());
      }

      // After $EndElements (which deal.II's reader does not read past) only
      // complete sections, none of those read before.
      void
      trailing_sections()
      {
        while (s.next())
          {
            if (!s.is_section_marker() || s.size() != 1 ||
                s[0].substr(0, 4) == "$End")
              s.fail("after $EndElements only complete sections ($Name ... "
                     "$EndName) may follow, found " +
                     s.line_text());
            const std::string section(s[0].substr(1));
            for (const char *known : {"MeshFormat",
                                      "PhysicalNames",
                                      "Entities",
                                      "PartitionedEntities",
                                      "Nodes",
                                      "Elements"})
              if (section == known)
                s.fail("a second $" + section +
                       " section: deal.II reads the first only (is this two "
                       "files joined?)");
            const std::size_t opened = s.line();
            do
              {
                if (!s.next())
                  s.fail_at(opened,
                            "section $" + section + " has no $End" + section +
                              ": the file is truncated");
            } while (!s.is("$End" + section));
          }
      }

      // What deal.II cannot represent: repeated tetrahedra, a face of more
      // than two, triangles that are no boundary face.
      void
      topology()
      {
        out.n_tetrahedra = tets.size();
        out.n_triangles  = tris.size();
        if (tets.empty())
          s.fail_file("did not find any cells: the file holds no tetrahedra (" +
                      str(tris.size()) + " triangles, " + str(out.n_other) +
                      " lines and points); clbc needs a volume mesh of "
                      "tetrahedra (Gmsh: mesh in 3D, gmsh -3)");
        for (auto &t : tets)
          std::sort(t.n.begin(), t.n.end());
        std::sort(tets.begin(), tets.end(), [](const Tet &a, const Tet &b) {
          return a.n < b.n;
        });
        for (std::size_t i = 1; i < tets.size(); ++i)
          if (tets[i].n == tets[i - 1].n)
            s.fail_at(std::max(tets[i].line, tets[i - 1].line),
                      "the tetrahedron has the same four nodes as the one at "
                      "line " +
                        str(std::min(tets[i].line, tets[i - 1].line)) +
                        " (a repeated element, or a volume in two physical "
                        "groups)");
        std::vector<Face> faces;
        faces.reserve(4 * tets.size());
        for (const auto &t : tets)
          for (unsigned int omit = 0; omit < 4; ++omit)
            {
              Face f;
              for (unsigned int k = 0, j = 0; k < 4; ++k)
                if (k != omit)
                  f.n[j++] = t.n[k];
              f.line = t.line;
              faces.push_back(f);
            }
        tets.clear();
        tets.shrink_to_fit();
        const auto by_nodes = [](const Face &a, const Face &b) {
          return a.n < b.n;
        };
        std::sort(faces.begin(), faces.end(), by_nodes);
        for (std::size_t i = 2; i < faces.size(); ++i)
          if (faces[i].n == faces[i - 2].n)
            s.fail_at(faces[i].line,
                      "the tetrahedra at lines " + str(faces[i - 2].line) +
                        ", " + str(faces[i - 1].line) + " and " +
                        str(faces[i].line) + " share the face with nodes " +
                        nodes_text(faces[i].n) +
                        ": a face belongs to at most two tetrahedra");
        for (auto &t : tris)
          {
            std::sort(t.n.begin(), t.n.end());
            const auto r = std::equal_range(faces.begin(),
                                            faces.end(),
                                            Face{t.n, 0},
                                            by_nodes);
            if (r.first == r.second)
              s.fail_at(t.line,
                        "the triangle with nodes " + nodes_text(t.n) +
                          " is not a face of any tetrahedron: deal.II reads "
                          "triangles as boundary faces (leave its surface out "
                          "of the physical groups, or the file is damaged)");
            if (r.second - r.first == 2)
              s.fail_at(t.line,
                        "the triangle with nodes " + nodes_text(t.n) +
                          " is the interior face between the tetrahedra at "
                          "lines " +
                          str(r.first->line) + " and " +
                          str((r.first + 1)->line) +
                          ": deal.II reads triangles as boundary faces only, "
                          "so its physical tag " +
                          str(t.physical) +
                          " cannot be a boundary id: no load (e.g. "
                          "Loads/Traction) or condition can act on an interior "
                          "face, and it has no boundary face (define physical "
                          "groups that leave the inner surface out; without "
                          "any, Gmsh saves every triangle)");
          }
        std::sort(tris.begin(), tris.end(), [](const Tri &a, const Tri &b) {
          return a.n < b.n || (a.n == b.n && a.physical < b.physical);
        });
        for (std::size_t i = 1; i < tris.size(); ++i)
          if (tris[i].n == tris[i - 1].n &&
              tris[i].physical != tris[i - 1].physical)
            s.fail_at(std::max(tris[i].line, tris[i - 1].line),
                      "the triangle with nodes " + nodes_text(tris[i].n) +
                        " comes again with another physical tag (" +
                        str(tris[i].physical) + " and " +
                        str(tris[i - 1].physical) + ", also at line " +
                        str(std::min(tris[i].line, tris[i - 1].line)) +
                        "): a boundary face has one boundary id");
      }

      static std::string
      nodes_text(const std::array<int, 3> &n)
      {
        return str(n[0]) + ", " + str(n[1]) + ", " + str(n[2]);
      }

      Scanner                                    s;
      const std::size_t                          size;
      bool                                       v4  = false;
      bool                                       v40 = false; // 4.0, not 4.1
      bool                                       have_entities = false;
      const bool                                 part; // a part file allowed
      struct PartEntity
      {
        int              parent_dim = -1;
        int              physical   = 0;
        std::vector<int> partitions;
      };
      std::array<std::map<int, PartEntity>, 4>   part_entity;
      MshContents                                out;
      std::array<std::map<int, int>, 4>          entity_physical;
      std::vector<std::pair<int, std::uint32_t>> nodes; // tag, line
      std::vector<std::uint32_t>                 dense; // line by tag, 0: none
      bool                                       sparse = false;
      std::vector<Tet>                           tets;
      std::vector<Tri>                           tris;
      MshEntries                                *entries;
    };
  } // namespace

  MshContents
  check_msh(std::string_view   text,
            const std::string &name,
            MshEntries        *entries,
            const bool         part)
  {
    return Checker(text, name, entries, part).run();
  }

  MshEntries
  read_msh_entries(const std::string &file,
                   MshContents       *contents,
                   const bool         part)
  {
    MshEntries  entries;
    std::string text;
    {
      std::ifstream in(file, std::ios::binary);
      if (!in)
        throw std::runtime_error("cannot open mesh file '" + file + "'");
      in.seekg(0, std::ios::end);
      const auto size = in.tellg();
      in.seekg(0, std::ios::beg);
      if (size > 0)
        {
          text.resize(static_cast<std::size_t>(size));
          in.read(text.data(), size);
        }
      if (!in && !(size == 0 && in.eof()))
        throw std::runtime_error("cannot read mesh file '" + file + "'");
    }
    const MshContents c = check_msh(text, file, &entries, part);
    if (contents)
      *contents = c;
    return entries;
  }
} // namespace clbc::mesh
