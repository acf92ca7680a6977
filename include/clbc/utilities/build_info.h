// Which program a run is: version, source and build. A checkpoint records the
// writer's and a restart compares it with its own, since only the same
// program on the same libraries repeats the arithmetic bit for bit.
#ifndef clbc_utilities_build_info_h
#define clbc_utilities_build_info_h

#include <string>

namespace clbc::utilities
{
  struct BuildInfo
  {
    std::string version;      // CLBC_VERSION
    std::string git_revision; // git describe --always --dirty
    std::string source_diff;  // a hash of a -dirty tree's changes, else ""
    /// What else decides the arithmetic: the force loop's vector width and
    /// instruction set, the compiler, the build type, and the shared
    /// libraries whose results or sums enter (deal.II, glibc's libm and
    /// libmvec, MPI), e.g. "simd width 8 (avx512f avx2 fma), GCC 12.2.0,
    /// Release, deal.II 9.4.1, glibc 2.36, Open MPI v4.1.4".
    std::string build;

    bool
    operator==(const BuildInfo &other) const;

    /// e.g. "clbc 0.1.0 (292ef07-dirty, diff 3fa1c2d0e9b1), simd width 8 ..."
    std::string
    describe() const;
  };

  /// This program's (the libraries as loaded).
  BuildInfo
  this_build();
} // namespace clbc::utilities

#endif
