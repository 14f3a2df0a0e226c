// The decoded-chunk cache of out-of-core reads (lucent/io/ome_zarr.h): a list in order of
// use with an index by (level, chunk), evicting from the least recently used end.
#include <lucent/io/ome_zarr.h>

#include <algorithm>
#include <list>
#include <mutex>
#include <unordered_map>
#include <utility>

namespace lucent::io {

struct ChunkCache::State {
    using Key = std::pair<int, std::int64_t>;
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            return std::hash<std::int64_t>()(k.second * 64 + k.first);
        }
    };
    struct Entry {
        Key key;
        Chunk bytes;
    };
    mutable std::mutex mutex;
    std::list<Entry> used;  // most recently used first
    std::unordered_map<Key, std::list<Entry>::iterator, KeyHash> index;
    std::uint64_t bytes = 0, peak = 0;
    std::int64_t hits = 0, misses = 0;
};

ChunkCache::ChunkCache(std::uint64_t budgetBytes)
    : budget_(budgetBytes), state_(std::make_unique<State>()) {}

ChunkCache::~ChunkCache() = default;

ChunkCache::Chunk ChunkCache::find(int level, std::int64_t chunk) {
    std::lock_guard lock(state_->mutex);
    const auto it = state_->index.find({level, chunk});
    if (it == state_->index.end()) {
        ++state_->misses;
        return nullptr;
    }
    ++state_->hits;
    state_->used.splice(state_->used.begin(), state_->used, it->second);
    return it->second->bytes;
}

void ChunkCache::insert(int level, std::int64_t chunk, Chunk bytes) {
    if (!bytes || bytes->size() > budget_)
        return;
    std::lock_guard lock(state_->mutex);
    State& s = *state_;
    if (s.index.count({level, chunk}))
        return;  // another thread read it meanwhile
    while (!s.used.empty() && s.bytes + bytes->size() > budget_) {
        s.bytes -= s.used.back().bytes->size();
        s.index.erase(s.used.back().key);
        s.used.pop_back();
    }
    s.bytes += bytes->size();
    s.peak = std::max(s.peak, s.bytes);
    s.used.push_front({{level, chunk}, std::move(bytes)});
    s.index[{level, chunk}] = s.used.begin();
}

std::uint64_t ChunkCache::bytes() const {
    std::lock_guard lock(state_->mutex);
    return state_->bytes;
}

std::uint64_t ChunkCache::peakBytes() const {
    std::lock_guard lock(state_->mutex);
    return state_->peak;
}

std::int64_t ChunkCache::hits() const {
    std::lock_guard lock(state_->mutex);
    return state_->hits;
}

std::int64_t ChunkCache::misses() const {
    std::lock_guard lock(state_->mutex);
    return state_->misses;
}

}  // namespace lucent::io
