#include "otmesh/vector.hpp"

#include <cstdlib>
#include <list>
#include <mutex>
#include <string>
#include <utility>

#if defined(__linux__)
#include <unistd.h>
#endif

namespace otmesh {

struct BlockCache::Impl {
    mutable std::mutex mutex;
    std::list<std::pair<std::size_t, void*>> blocks;  ///< most recently freed first.
    std::size_t bytes = 0;
};

BlockCache::BlockCache() : impl_(new Impl) {
    std::size_t limit = std::size_t(8) << 30;
#if defined(__linux__)
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) limit = std::min(limit, std::size_t(pages) * std::size_t(page) / 4);
#endif
    if (const char* env = std::getenv("OTMESH_CACHE_BYTES")) {
        try {
            limit = std::size_t(std::stoull(env));
        } catch (...) {
        }
    }
    limit_ = limit;
}

BlockCache& BlockCache::instance() {
    static BlockCache cache;  // never destroyed before the vectors it serves (the process ends)
    return cache;
}

void* BlockCache::take(std::size_t bytes) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (auto it = impl_->blocks.begin(); it != impl_->blocks.end(); ++it)
        if (it->first == bytes) {
            void* p = it->second;
            impl_->bytes -= bytes;
            impl_->blocks.erase(it);
            return p;
        }
    return nullptr;
}

bool BlockCache::give(void* p, std::size_t bytes) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (bytes > limit_) return false;
    while (impl_->bytes + bytes > limit_ && !impl_->blocks.empty()) {  // evict the oldest
        std::free(impl_->blocks.back().second);
        impl_->bytes -= impl_->blocks.back().first;
        impl_->blocks.pop_back();
    }
    impl_->blocks.emplace_front(bytes, p);
    impl_->bytes += bytes;
    return true;
}

std::size_t BlockCache::release() {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    const std::size_t out = impl_->bytes;
    for (auto& [b, p] : impl_->blocks) std::free(p);
    impl_->blocks.clear();
    impl_->bytes = 0;
    return out;
}

std::size_t BlockCache::bytes() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->bytes;
}

}  // namespace otmesh
