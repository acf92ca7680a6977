#include <clbc/model/simd.h>
#include <clbc/source_diff.h>
#include <clbc/utilities/build_info.h>
#include <clbc/version.h>

#include <deal.II/base/config.h>

#include <gnu/libc-version.h>
#include <mpi.h>

namespace clbc::utilities
{
  bool
  BuildInfo::operator==(const BuildInfo &other) const
  {
    return version == other.version && git_revision == other.git_revision &&
           source_diff == other.source_diff && build == other.build;
  }

  std::string
  BuildInfo::describe() const
  {
    return "clbc " + version + " (" + git_revision +
           (source_diff.empty() ? "" : ", diff " + source_diff) + ")" +
           (build.empty() ? "" : ", " + build);
  }

  BuildInfo
  this_build()
  {
    // the instruction sets the force loop may use (CLBC_NATIVE)
    std::string isa;
#if defined(__AVX512F__)
    isa += " avx512f";
#endif
#if defined(__AVX2__)
    isa += " avx2";
#endif
#if defined(__FMA__)
    isa += " fma";
#endif
    if (isa.empty())
      isa = " baseline";
#if defined(__clang__)
    const std::string compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
    const std::string compiler = "GCC " __VERSION__;
#else
    const std::string compiler = "unknown compiler";
#endif
#ifndef CLBC_BUILD_TYPE
#  define CLBC_BUILD_TYPE "unknown build type"
#endif
    // e.g. "Open MPI v4.1.4, package: ..., ident: ...": the first part
    char mpi[MPI_MAX_LIBRARY_VERSION_STRING] = {};
    int  length                              = 0;
    MPI_Get_library_version(mpi, &length);
    std::string mpi_version(mpi, length);
    mpi_version = mpi_version.substr(0, mpi_version.find_first_of(",\n"));

    BuildInfo b;
    b.version      = CLBC_VERSION;
    b.git_revision = CLBC_GIT_REVISION;
    b.source_diff  = CLBC_SOURCE_DIFF;
    b.build        = "simd width " + std::to_string(model::simd::width) + " (" +
              isa.substr(1) + "), " + compiler +
              ", " CLBC_BUILD_TYPE ", deal.II " DEAL_II_PACKAGE_VERSION
              ", glibc " +
              gnu_get_libc_version() + ", " + mpi_version;
    return b;
  }
} // namespace clbc::utilities
