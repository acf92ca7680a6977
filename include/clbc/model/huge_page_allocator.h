// An allocator for the force loop's large arrays that asks Linux for
// transparent huge pages (2 MiB) where the system leaves it to the program
// (/sys/kernel/mm/transparent_hugepage/enabled = madvise, Debian's default).
// The force loop reads node rows and records at scattered addresses and
// streams the per-cell arrays: with 4 KiB pages a step misses the TLB
// thousands of times. (The positions, which the caller owns, are not on it.)
// Small arrays, and systems without madvise, get ordinary memory.
#ifndef clbc_model_huge_page_allocator_h
#define clbc_model_huge_page_allocator_h

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#  include <sys/mman.h>
#endif

namespace clbc::model
{
  template <class T>
  struct HugePageAllocator
  {
    using value_type = T;

    /// Arrays of at least this many bytes are placed on 2 MiB boundaries,
    /// their size rounded up to whole huge pages (at most 2 MiB wasted per
    /// array, and only for arrays of 512 KiB or more).
    static constexpr std::size_t huge_page = std::size_t(2) << 20;
    static constexpr std::size_t threshold = huge_page / 4;

    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U> &)
    {}

    T *
    allocate(const std::size_t n)
    {
      const std::size_t bytes = n * sizeof(T);
      // small arrays on cache lines (and at least T's own alignment)
      const std::size_t align =
        bytes < threshold ? std::max<std::size_t>(alignof(T), 64) : huge_page;
      const std::size_t rounded = (bytes + align - 1) / align * align;
      void             *p = std::aligned_alloc(align, std::max(rounded, align));
      if (p == nullptr)
        throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      // advice only: without transparent huge pages the pages stay small
      if (align == huge_page)
        madvise(p, rounded, MADV_HUGEPAGE);
#endif
      return static_cast<T *>(p);
    }

    void
    deallocate(T *p, std::size_t) noexcept
    {
      std::free(p);
    }

    template <class U>
    bool
    operator==(const HugePageAllocator<U> &) const
    {
      return true;
    }
    template <class U>
    bool
    operator!=(const HugePageAllocator<U> &) const
    {
      return false;
    }
  };

  /// A std::vector on HugePageAllocator.
  template <class T>
  using hot_vector = std::vector<T, HugePageAllocator<T>>;
} // namespace clbc::model

#endif
