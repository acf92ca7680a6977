#include <clbc/io/hdf5_file.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <hdf5.h>
#include <limits>
#include <type_traits>

namespace clbc::io
{
  static_assert(std::is_same_v<hid_t, std::int64_t>,
                "Hdf5File keeps HDF5 ids as int64");
#ifndef H5_HAVE_PARALLEL
#  error "clbc's checkpoints need a parallel HDF5 (libhdf5-openmpi-dev)"
#endif

  namespace
  {
    // The innermost message of HDF5's error stack (e.g. "truncated file:
    // eof = ..., sb_eof = ..."), then clears it.
    std::string
    hdf5_message()
    {
      std::string m;
      H5Ewalk2(
        H5E_DEFAULT,
        H5E_WALK_DOWNWARD,
        [](unsigned int, const H5E_error2_t *e, void *data) -> herr_t {
          if (e->desc != nullptr && *e->desc != '\0')
            *static_cast<std::string *>(data) = e->desc;
          return 0;
        },
        &m);
      H5Eclear2(H5E_DEFAULT);
      return m;
    }

    template <typename T>
    hid_t
    memory_type()
    {
      if constexpr (std::is_same_v<T, double>)
        return H5T_NATIVE_DOUBLE;
      else if constexpr (std::is_same_v<T, std::uint64_t>)
        return H5T_NATIVE_UINT64;
      else if constexpr (std::is_same_v<T, std::uint32_t>)
        return H5T_NATIVE_UINT32;
      else
        {
          static_assert(std::is_same_v<T, unsigned char>);
          return H5T_NATIVE_UCHAR;
        }
    }

    template <typename T>
    H5T_class_t
    type_class()
    {
      return std::is_same_v<T, double> ? H5T_FLOAT : H5T_INTEGER;
    }

    // Closes an HDF5 id of any kind at the end of a scope.
    struct Id
    {
      hid_t id;
      herr_t (*closer)(hid_t);
      ~Id()
      {
        if (id >= 0)
          closer(id);
      }
      operator hid_t() const
      {
        return id;
      }
    };
  } // namespace

  Hdf5File::Hdf5File(const std::string &path, const Mode mode, MPI_Comm comm)
    : path(path)
    , comm(comm)
    , reading(mode == Mode::read)
  {
    // errors are reported by the caller, with the file's name
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const Id fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
    H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
    file = reading ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl) :
                     H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (file < 0)
      fail(std::string(reading ? "cannot open it as an HDF5 file" :
                                 "cannot create it") +
           ": " + hdf5_message());
  }

  Hdf5File::~Hdf5File()
  {
    if (file >= 0)
      H5Fclose(file);
  }

  std::string
  Hdf5File::close()
  {
    if (file >= 0)
      {
        check(H5Fclose(file), "closing (flushing) the file failed");
        // a close that failed (a full disk) may leave the id open
        for (int attempt = 0; attempt < 4 && H5Iis_valid(file) > 0; ++attempt)
          H5Fclose(file);
        H5Eclear2(H5E_DEFAULT);
        file = -1;
      }
    return agreed_error();
  }

  std::string
  Hdf5File::agreed_error()
  {
    for (const auto &e : dealii::Utilities::MPI::all_gather(comm, first_error))
      if (!e.empty())
        return e;
    return "";
  }

  void
  Hdf5File::fail(const std::string &what)
  {
    if (first_error.empty())
      first_error = what;
  }

  void
  Hdf5File::check(const std::int64_t status, const std::string &what)
  {
    if (status < 0)
      {
        const std::string m = hdf5_message();
        fail(what + (m.empty() ? std::string() : ": " + m));
      }
  }

  bool
  Hdf5File::skip() const
  {
    // Writes go on after an error (their collectives must match on every
    // rank); reads are independent and stop at the first.
    return file < 0 || (reading && !first_error.empty());
  }

  // ------------------------------------------------------------ attributes

  namespace
  {
    template <typename T>
    void
    write_attribute(const hid_t        file,
                    const std::string &name,
                    const T            value,
                    std::string       &error)
    {
      const Id space{H5Screate(H5S_SCALAR), H5Sclose};
      const Id a{H5Acreate2(file,
                            name.c_str(),
                            memory_type<T>(),
                            space,
                            H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Aclose};
      if (a < 0 || H5Awrite(a, memory_type<T>(), &value) < 0)
        error = "cannot write attribute '" + name + "': " + hdf5_message();
    }

    template <typename T>
    T
    read_attribute(const hid_t        file,
                   const std::string &name,
                   std::string       &error)
    {
      T  value = 0;
      Id a{H5Aopen(file, name.c_str(), H5P_DEFAULT), H5Aclose};
      if (a < 0)
        {
          error = "no attribute '" + name + "'";
          H5Eclear2(H5E_DEFAULT);
          return 0;
        }
      const Id type{H5Aget_type(a), H5Tclose};
      const Id space{H5Aget_space(a), H5Sclose};
      if (H5Tget_class(type) != type_class<T>() || H5Tget_size(type) != 8 ||
          H5Sget_simple_extent_npoints(space) != 1)
        error = "attribute '" + name + "' is not a " +
                (std::is_same_v<T, double> ? "double" : "64-bit integer");
      else if (H5Aread(a, memory_type<T>(), &value) < 0)
        error = "cannot read attribute '" + name + "': " + hdf5_message();
      return value;
    }
  } // namespace

  void
  Hdf5File::write(const std::string &name, const double value)
  {
    if (skip())
      return;
    std::string e;
    write_attribute(file, name, value, e);
    if (!e.empty())
      fail(e);
  }

  void
  Hdf5File::write(const std::string &name, const std::uint64_t value)
  {
    if (skip())
      return;
    std::string e;
    write_attribute(file, name, value, e);
    if (!e.empty())
      fail(e);
  }

  bool
  Hdf5File::has_attribute(const std::string &name)
  {
    if (skip())
      return false;
    const htri_t e = H5Aexists(file, name.c_str());
    H5Eclear2(H5E_DEFAULT);
    return e > 0;
  }

  double
  Hdf5File::read_double(const std::string &name)
  {
    if (skip())
      return 0.;
    std::string  e;
    const double v = read_attribute<double>(file, name, e);
    if (!e.empty())
      fail(e);
    return v;
  }

  std::uint64_t
  Hdf5File::read_uint64(const std::string &name)
  {
    if (skip())
      return 0;
    std::string e;
    const auto  v = read_attribute<std::uint64_t>(file, name, e);
    if (!e.empty())
      fail(e);
    return v;
  }

  // ------------------------------------------------------------- datasets

  template <typename T>
  void
  Hdf5File::write_distributed(const std::string    &name,
                              const std::vector<T> &rows,
                              const unsigned int    width,
                              const bool            replicated)
  {
    if (file < 0)
      return;
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    std::uint64_t      mine = rows.size() / width, offset = 0, total = mine;
    if (replicated)
      mine = rank == 0 ? mine : 0;
    else
      {
        MPI_Exscan(&mine, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
        if (rank == 0)
          offset = 0;
        MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
      }
    const hsize_t dims[2] = {total, width};
    const Id      fspace{H5Screate_simple(2, dims, nullptr), H5Sclose};
    const Id      lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
    H5Pset_create_intermediate_group(lcpl, 1);
    const Id d{H5Dcreate2(file,
                          name.c_str(),
                          memory_type<T>(),
                          fspace,
                          lcpl,
                          H5P_DEFAULT,
                          H5P_DEFAULT),
               H5Dclose};
    check(d, "cannot create dataset '" + name + "'");
    if (d < 0 || total == 0)
      return;
    const hsize_t start[2] = {offset, 0}, count[2] = {mine, width};
    const Id      mspace{H5Screate_simple(2, count, nullptr), H5Sclose};
    if (mine > 0)
      H5Sselect_hyperslab(
        fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
    else
      {
        H5Sselect_none(fspace);
        H5Sselect_none(mspace);
      }
    const Id dxpl{H5Pcreate(H5P_DATASET_XFER), H5Pclose};
    H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
    const T dummy{};
    check(H5Dwrite(d,
                   memory_type<T>(),
                   mspace,
                   fspace,
                   dxpl,
                   mine > 0 ? static_cast<const void *>(rows.data()) : &dummy),
          "writing dataset '" + name + "' failed");
  }

  template <typename T>
  void
  Hdf5File::write_blocks(
    const std::string                                            &name,
    const std::uint64_t                                           mine,
    const unsigned int                                            width,
    const std::function<void(std::uint64_t, std::uint64_t, T *)> &fill,
    const std::uint64_t                                           block_rows)
  {
    if (file < 0)
      return;
    const unsigned int  rank   = dealii::Utilities::MPI::this_mpi_process(comm);
    const std::uint64_t block  = std::max<std::uint64_t>(block_rows, 1);
    std::uint64_t       offset = 0, total = mine;
    MPI_Exscan(&mine, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
    if (rank == 0)
      offset = 0;
    MPI_Allreduce(&mine, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
    std::uint64_t my_rounds = (mine + block - 1) / block, rounds = my_rounds;
    MPI_Allreduce(&my_rounds, &rounds, 1, MPI_UINT64_T, MPI_MAX, comm);

    const hsize_t dims[2] = {total, width};
    const Id      fspace{H5Screate_simple(2, dims, nullptr), H5Sclose};
    const Id      lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
    H5Pset_create_intermediate_group(lcpl, 1);
    // no modification times in the file: the same data, the same bytes
    const Id dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
    H5Pset_obj_track_times(dcpl, 0);
    const Id d{
      H5Dcreate2(
        file, name.c_str(), memory_type<T>(), fspace, lcpl, dcpl, H5P_DEFAULT),
      H5Dclose};
    check(d, "cannot create dataset '" + name + "'");
    if (d < 0 || total == 0)
      return;
    const Id dxpl{H5Pcreate(H5P_DATASET_XFER), H5Pclose};
    H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
    std::vector<T> buffer(std::min(block, mine) * width);
    for (std::uint64_t r = 0; r < rounds; ++r)
      {
        const std::uint64_t first = std::min(r * block, mine);
        const std::uint64_t n     = std::min(block, mine - first);
        const hsize_t start[2] = {offset + first, 0}, count[2] = {n, width};
        const hsize_t one[2] = {1, width};
        const Id      mspace{H5Screate_simple(2, n > 0 ? count : one, nullptr),
                        H5Sclose};
        if (n > 0)
          {
            fill(first, n, buffer.data());
            H5Sselect_hyperslab(
              fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
          }
        else
          {
            // this rank is done: it takes part in the collective with nothing
            H5Sselect_none(fspace);
            H5Sselect_none(mspace);
          }
        const T dummy{};
        check(H5Dwrite(d,
                       memory_type<T>(),
                       mspace,
                       fspace,
                       dxpl,
                       n > 0 ? static_cast<const void *>(buffer.data()) :
                               &dummy),
              "writing dataset '" + name + "' failed");
      }
  }

  void
  Hdf5File::write_rows_in_blocks(
    const std::string                                                 &name,
    const std::uint64_t                                                n_rows,
    const unsigned int                                                 width,
    const std::function<void(std::uint64_t, std::uint64_t, double *)> &fill,
    const std::uint64_t block_rows)
  {
    write_blocks(name, n_rows, width, fill, block_rows);
  }

  void
  Hdf5File::write_rows_in_blocks(
    const std::string  &name,
    const std::uint64_t n_rows,
    const unsigned int  width,
    const std::function<void(std::uint64_t, std::uint64_t, std::uint64_t *)>
                       &fill,
    const std::uint64_t block_rows)
  {
    write_blocks(name, n_rows, width, fill, block_rows);
  }

  void
  Hdf5File::write_rows(const std::string         &name,
                       const std::vector<double> &rows,
                       const unsigned int         width)
  {
    write_distributed(name, rows, width, false);
  }

  void
  Hdf5File::write_rows(const std::string                &name,
                       const std::vector<std::uint64_t> &rows,
                       const unsigned int                width)
  {
    write_distributed(name, rows, width, false);
  }

  void
  Hdf5File::write_rows(const std::string                &name,
                       const std::vector<std::uint32_t> &rows,
                       const unsigned int                width)
  {
    write_distributed(name, rows, width, false);
  }

  void
  Hdf5File::write_table(const std::string         &name,
                        const std::vector<double> &rows,
                        const unsigned int         width)
  {
    write_distributed(name, rows, width, true);
  }

  void
  Hdf5File::write(const std::string &name, const std::string &text)
  {
    write_distributed(name,
                      std::vector<unsigned char>(text.begin(), text.end()),
                      1,
                      true);
  }

  std::pair<std::uint64_t, unsigned int>
  Hdf5File::shape(const std::string &name)
  {
    if (skip())
      return {0, 0};
    const Id d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
    if (d < 0)
      {
        H5Eclear2(H5E_DEFAULT);
        fail("no dataset '" + name + "'");
        return {0, 0};
      }
    const Id  space{H5Dget_space(d), H5Sclose};
    hsize_t   dims[2] = {0, 1};
    const int n       = H5Sget_simple_extent_ndims(space);
    if (n != 1 && n != 2)
      {
        fail("dataset '" + name + "' is not a table");
        return {0, 0};
      }
    H5Sget_simple_extent_dims(space, dims, nullptr);
    return {dims[0], static_cast<unsigned int>(dims[1])};
  }

  template <typename T>
  void
  Hdf5File::read_block(const std::string  &name,
                       const std::uint64_t first_row,
                       const std::uint64_t n_rows,
                       const unsigned int  width,
                       std::vector<T>     &out)
  {
    out.assign(n_rows * width, T{});
    if (skip())
      return;
    const Id d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
    if (d < 0)
      {
        H5Eclear2(H5E_DEFAULT);
        fail("no dataset '" + name + "'");
        return;
      }
    const Id  type{H5Dget_type(d), H5Tclose};
    const Id  fspace{H5Dget_space(d), H5Sclose};
    hsize_t   dims[2] = {0, 1};
    const int nd      = H5Sget_simple_extent_ndims(fspace);
    if (nd == 1 || nd == 2)
      H5Sget_simple_extent_dims(fspace, dims, nullptr);
    if (H5Tget_class(type) != type_class<T>() ||
        H5Tget_size(type) != sizeof(T) || (nd != 1 && nd != 2) ||
        dims[1] != width || first_row + n_rows > dims[0])
      {
        fail("dataset '" + name + "' is not the expected table");
        return;
      }
    if (n_rows == 0)
      return;
    const hsize_t start[2] = {first_row, 0}, count[2] = {n_rows, width};
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const Id mspace{H5Screate_simple(nd, count, nullptr), H5Sclose};
    check(H5Dread(d, memory_type<T>(), mspace, fspace, H5P_DEFAULT, out.data()),
          "cannot read dataset '" + name + "'");
  }

  std::vector<double>
  Hdf5File::read_table(const std::string &name, const unsigned int width)
  {
    const auto [rows, w] = shape(name);
    std::vector<double> out;
    if (w != width && !skip())
      fail("dataset '" + name + "' has " + std::to_string(w) +
           " columns, expected " + std::to_string(width));
    read_block(name, 0, rows, width, out);
    return out;
  }

  std::vector<std::uint64_t>
  Hdf5File::read_uint64_table(const std::string &name, const unsigned int width)
  {
    const auto [rows, w] = shape(name);
    std::vector<std::uint64_t> out;
    if (w != width && !skip())
      fail("dataset '" + name + "' has " + std::to_string(w) +
           " columns, expected " + std::to_string(width));
    read_block(name, 0, rows, width, out);
    return out;
  }

  std::string
  Hdf5File::read_string(const std::string &name)
  {
    const auto                 rows = shape(name).first;
    std::vector<unsigned char> bytes;
    read_block(name, 0, rows, 1, bytes);
    return std::string(bytes.begin(), bytes.end());
  }

  void
  Hdf5File::read_rows_by_key(const std::string                &key_table,
                             const std::vector<std::uint64_t> &wanted,
                             const std::vector<std::string>   &tables,
                             std::vector<std::vector<double>> &out,
                             const std::string                &what,
                             std::vector<char>                *found_out)
  {
    const auto [n, key_width] = shape(key_table);
    std::vector<unsigned int> width;
    for (const auto &t : tables)
      {
        const auto [rows, w] = shape(t);
        if (rows != n && !skip())
          fail("dataset '" + t + "' has " + std::to_string(rows) + " rows, '" +
               key_table + "' " + std::to_string(n));
        width.push_back(w);
      }
    if (key_width != 1 && !skip())
      fail("dataset '" + key_table + "' is not a key column");
    out.resize(tables.size());
    for (unsigned int j = 0; j < tables.size(); ++j)
      out[j].assign(wanted.size() * width[j],
                    std::numeric_limits<double>::quiet_NaN());
    std::vector<char> found(wanted.size(), 0);
    // blocks of rows: memory bounded whatever the file's size
    const std::uint64_t                                block = 1 << 16;
    std::vector<std::uint64_t>                         keys;
    std::vector<double>                                values;
    std::vector<std::pair<std::uint64_t, std::size_t>> hits;
    for (std::uint64_t first = 0; first < n && !skip(); first += block)
      {
        const std::uint64_t m = std::min(block, n - first);
        read_block(key_table, first, m, 1, keys);
        hits.clear();
        for (std::uint64_t i = 0; i < m; ++i)
          {
            const auto it =
              std::lower_bound(wanted.begin(), wanted.end(), keys[i]);
            if (it != wanted.end() && *it == keys[i])
              {
                const std::size_t j = it - wanted.begin();
                if (found[j])
                  fail("dataset '" + key_table + "' holds the key " +
                       std::to_string(keys[i]) + " twice");
                found[j] = 1;
                hits.emplace_back(i, j);
              }
          }
        if (hits.empty())
          continue;
        for (unsigned int t = 0; t < tables.size(); ++t)
          {
            read_block(tables[t], first, m, width[t], values);
            for (const auto &[i, j] : hits)
              std::copy_n(values.begin() + i * width[t],
                          width[t],
                          out[t].begin() + j * width[t]);
          }
      }
    if (found_out != nullptr)
      {
        *found_out = found;
        return;
      }
    const auto missing = std::count(found.begin(), found.end(), 0);
    if (missing > 0 && !skip())
      fail(std::to_string(missing) + " of this rank's " +
           std::to_string(wanted.size()) + " " + what + " are not in the file");
  }
} // namespace clbc::io
