#pragma once
/// \file vector.hpp
/// The array type of grid functions: std::vector<double> with an allocator that backs large
/// arrays (>= 4 MiB) by transparent huge pages where the system offers them (Linux
/// madvise(MADV_HUGEPAGE)), and that does not initialise elements: `Vector v(n)` and
/// `v.resize(n)` leave them undefined, so that the first kernel to write an array (a threaded
/// one) is the first to touch its pages. A 3-D solve touches gigabytes for the first time;
/// measured here, one thread touching 4 KiB pages costs 0.5 s per GiB, two threads touching huge
/// pages 0.2 s. Write `Vector v(n, 0.0)` or call parallel_fill when zeros are needed.
///
/// Freed blocks of 64 KiB or more are kept in a bounded cache (BlockCache) and handed to the next
/// allocation of the same size (in whole pages; huge pages from 4 MiB), so that repeated solves of
/// one size (a time loop, a benchmark) do not fault and zero their working set again (malloc
/// returns such blocks to the system: measured at 257^2, the page faults were 11% of a warm
/// solve's time): up to a quarter of the machine's memory and at most 8 GiB
/// (the environment variable OTMESH_CACHE_BYTES overrides it; 0 disables the cache), returned to
/// the system by release_cached_memory().

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace otmesh {

/// The cache of freed large blocks (see the file comment). Thread-safe.
class BlockCache {
public:
    static BlockCache& instance();
    /// A cached block of exactly `bytes` (a multiple of the huge page size), or null.
    void* take(std::size_t bytes);
    /// Keep a block for reuse; false if the cache is full (the caller frees it).
    bool give(void* p, std::size_t bytes);
    /// Free every cached block; returns the bytes released.
    std::size_t release();
    /// Bytes held now, and the most the cache holds.
    std::size_t bytes() const;
    std::size_t limit() const { return limit_; }

private:
    BlockCache();
    struct Impl;
    Impl* impl_;
    std::size_t limit_ = 0;
};

/// Free the cached blocks (what a long-running program calls after its large solves).
inline std::size_t release_cached_memory() { return BlockCache::instance().release(); }

template <class T>
struct PageAllocator {
    using value_type = T;
    static constexpr std::size_t kHugePage = std::size_t(2) << 20;
    static constexpr std::size_t kThreshold = std::size_t(4) << 20;  ///< huge pages from here on.
    static constexpr std::size_t kPage = 4096;
    static constexpr std::size_t kCached = std::size_t(64) << 10;  ///< blocks cached from here on.

    PageAllocator() noexcept = default;
    template <class U>
    PageAllocator(const PageAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes >= kCached) {
            const std::size_t rounded = cached_size(bytes);
            if (void* cached = BlockCache::instance().take(rounded)) return static_cast<T*>(cached);
            void* p = bytes >= kThreshold ? std::aligned_alloc(kHugePage, rounded) : std::malloc(rounded);
            if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
            if (bytes >= kThreshold) madvise(p, rounded, MADV_HUGEPAGE);  // advice only: ignored where unsupported
#endif
            return static_cast<T*>(p);
        }
        void* p = std::malloc(bytes ? bytes : sizeof(T));
        if (!p) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        const std::size_t bytes = n * sizeof(T);
        if (bytes >= kCached && BlockCache::instance().give(p, cached_size(bytes))) return;
        std::free(p);
    }
    /// The size of the cached block that holds `bytes`: whole huge pages from kThreshold on,
    /// whole pages below.
    static constexpr std::size_t cached_size(std::size_t bytes) {
        const std::size_t unit = bytes >= kThreshold ? kHugePage : kPage;
        return (bytes + unit - 1) / unit * unit;
    }

    /// Default-initialise (for double: leave undefined) instead of value-initialising.
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <class T, class U>
bool operator==(const PageAllocator<T>&, const PageAllocator<U>&) noexcept {
    return true;
}
template <class T, class U>
bool operator!=(const PageAllocator<T>&, const PageAllocator<U>&) noexcept {
    return false;
}

/// A large array of T (elements start undefined).
template <class T>
using Array = std::vector<T, PageAllocator<T>>;

/// A grid function or any other large array of doubles (elements start undefined).
using Vector = Array<double>;

/// v[k] = value for all k, threaded (so a new array's pages are first touched in parallel).
template <class T>
inline void parallel_fill(Array<T>& v, T value) {
    const std::ptrdiff_t n = std::ptrdiff_t(v.size());
    T* p = v.data();
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < n; ++k) p[k] = value;
}

/// An Array of n copies of value, filled in parallel.
template <class T>
inline Array<T> filled(std::size_t n, T value) {
    Array<T> v(n);
    parallel_fill(v, value);
    return v;
}

}  // namespace otmesh
