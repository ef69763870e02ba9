#pragma once
/// \file vector.hpp
/// The array type of grid functions: std::vector<double> with an allocator that backs large
/// arrays (>= 4 MiB) by transparent huge pages where the system offers them (Linux
/// madvise(MADV_HUGEPAGE)), and that does not initialise elements: `Vector v(n)` and
/// `v.resize(n)` leave them undefined, so that the first kernel to write an array (a threaded
/// one) is the first to touch its pages. A 3-D solve touches gigabytes for the first time;
/// measured here, one thread touching 4 KiB pages costs 0.5 s per GiB, two threads touching huge
/// pages 0.2 s. Write `Vector v(n, 0.0)` or call parallel_fill when zeros are needed.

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

template <class T>
struct PageAllocator {
    using value_type = T;
    static constexpr std::size_t kHugePage = std::size_t(2) << 20;
    static constexpr std::size_t kThreshold = std::size_t(4) << 20;

    PageAllocator() noexcept = default;
    template <class U>
    PageAllocator(const PageAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes >= kThreshold) {
            const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
            void* p = std::aligned_alloc(kHugePage, rounded);
            if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
            madvise(p, rounded, MADV_HUGEPAGE);  // advice only: ignored where unsupported
#endif
            return static_cast<T*>(p);
        }
        void* p = std::malloc(bytes ? bytes : sizeof(T));
        if (!p) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) noexcept { std::free(p); }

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
