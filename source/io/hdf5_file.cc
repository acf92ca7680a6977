#include <clbc/io/hdf5_file.h>

#include <cstdio>
#include <filesystem>
#include <hdf5.h>
#include <stdexcept>
#include <unistd.h>

namespace clbc::io
{
  namespace
  {
    // closes an HDF5 handle at scope exit
    struct Handle
    {
      hid_t id;
      herr_t (*close)(hid_t);
      ~Handle()
      {
        if (id >= 0)
          close(id);
      }
    };
  } // namespace

  void
  write_hdf5_file(const std::string            &path,
                  const std::vector<H5Dataset> &datasets)
  {
    const std::string tmp  = path + ".tmp." + std::to_string(::getpid());
    auto              fail = [&](const std::string &what) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write file '" + path + "': " + what);
    };
    {
      Handle file{
        H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
        H5Fclose};
      if (file.id < 0)
        fail("H5Fcreate failed");
      for (const auto &d : datasets)
        {
          const bool        is_double = d.data.index() == 0;
          const std::size_t n =
            is_double ? std::get<0>(d.data).size() : std::get<1>(d.data).size();
          if (d.columns == 0 || n % d.columns != 0)
            fail("dataset '" + d.name + "' is not a table");
          const hsize_t dims[2] = {n / d.columns, d.columns};
          Handle space{H5Screate_simple(d.columns > 1 ? 2 : 1, dims, nullptr),
                       H5Sclose};
          const hid_t type = is_double ? H5T_NATIVE_DOUBLE : H5T_NATIVE_UINT32;
          Handle      set{H5Dcreate2(file.id,
                                d.name.c_str(),
                                type,
                                space.id,
                                H5P_DEFAULT,
                                H5P_DEFAULT,
                                H5P_DEFAULT),
                     H5Dclose};
          if (space.id < 0 || set.id < 0)
            fail("cannot create dataset '" + d.name + "'");
          const void *values =
            is_double ? static_cast<const void *>(std::get<0>(d.data).data()) :
                        static_cast<const void *>(std::get<1>(d.data).data());
          if (n > 0 &&
              H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
            fail("cannot write dataset '" + d.name + "' (disk full?)");
        }
      const hid_t id = file.id;
      file.id        = -1;
      if (H5Fclose(id) < 0)
        fail("H5Fclose failed (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec)
      fail(ec.message());
  }
} // namespace clbc::io
