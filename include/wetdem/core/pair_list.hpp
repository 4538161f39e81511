// Candidate pairs as a half list in CSR form: row i holds partners j > i in ascending order.
// Each entry has a `closed` byte (the contact was touching at the last evaluation) and, for laws
// with history, its state stored alongside (contiguous, no per-contact allocation): an open
// entry costs one byte, never its state. On a rebuild the history of every pair present in both
// lists is carried over; on reordering or removal of particles the list is remapped first.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "parallel.hpp"

namespace wetdem {

/// An allocator whose resize() leaves the new elements unconstructed, for plain aggregates of
/// numbers (implicit-lifetime types: the allocated storage holds them) whose every element is
/// written before it is read. The contact histories: a history is read only while its contact
/// is closed, and the pass value-initialises it on the step the contact closes (close_entry,
/// zero_state); so a list build sizes its buffers without a serial zeroing pass (after each
/// spatial sort two thirds of settle10k's list was zeroed so: 16 ms of a two-thread run). The
/// scene's scratch lists (active_entries) too.
template <class T>
struct uninitialized_allocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = uninitialized_allocator<U>;
    };
    uninitialized_allocator() noexcept = default;
    template <class U>
    uninitialized_allocator(const uninitialized_allocator<U>&) noexcept {}
    template <class U>
    void construct(U*) noexcept {
        static_assert(std::is_trivially_copyable_v<U> && std::is_trivially_destructible_v<U>,
                      "uninitialized_allocator holds plain aggregates of numbers only");
    }
    template <class U, class A0, class... A>
    void construct(U* p, A0&& a0, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A0>(a0), std::forward<A>(a)...);
    }
};
/// A vector whose resize() leaves the new elements unconstructed (uninitialized_allocator).
template <class T>
using uninitialized_vector = std::vector<T, uninitialized_allocator<T>>;

/// Topology only: what a neighbour search produces.
struct pair_topology {
    std::vector<std::uint32_t> row;      ///< size n + 1
    std::vector<std::uint32_t> partner;  ///< size m, partner > owner, ascending per row
    /// Periodic scenes: the partner's image per entry (periodic_box::code); empty otherwise.
    std::vector<std::uint8_t> image;

    std::size_t rows() const noexcept { return row.empty() ? 0 : row.size() - 1; }
    std::size_t size() const noexcept { return partner.size(); }
    void clear(std::size_t n) {
        row.assign(n + 1, 0);
        partner.clear();
        image.clear();
    }
};

inline constexpr std::uint32_t removed_index = std::numeric_limits<std::uint32_t>::max();

/// The liquid a bridge holds (m^3), by the particle it came from: `own` from the row's particle,
/// `partner` from its partner (a wall bridge has `own` only). Fixed when the bridge forms, freed
/// when it ruptures (the scene's bridge pass).
struct bridge_liquid {
    double own = 0, partner = 0;
    double total() const noexcept { return own + partner; }
};

/// `Bridged`: the list also keeps a liquid-bridge flag per entry (wet scenes with bridges): a
/// bridge formed at contact persists while the particles separate, so it outlives `closed`;
/// with it the liquid the bridge holds.
template <class State, bool Stored, bool Bridged = false>
class pair_list {
public:
    pair_topology topo;
    std::vector<std::uint8_t> closed;   ///< aligned with topo.partner
    /// aligned with topo.partner when Stored; an open entry's is undefined (uninitialized_allocator)
    uninitialized_vector<State> state;
    std::vector<std::uint8_t> bridged;  ///< aligned with topo.partner when Bridged
    std::vector<bridge_liquid> bridge_volume;  ///< aligned with topo.partner when Bridged
    /// Surface gap of each pair at the last build; the scene orders each row by it, so that a
    /// row can stop at the first pair that cannot have closed yet.
    std::vector<float> gap;

    std::size_t size() const noexcept { return topo.size(); }

    /// Replace the topology by a freshly built one and carry flags and histories over by
    /// (i, j); `fresh` gets the old topology back (its buffers are reused by the next build).
    /// Rows may be in any order (the scene orders them by gap): partners are matched by a
    /// linear scan of a row (rows are short). Without bridges only closed entries carry
    /// anything, so each is looked up in the new row; with bridges every new entry is looked up
    /// in the old row (a bridge outlives its contact). An entry stays closed only where
    /// still_closed(b) holds for its new index b (the scene: its gap at the build is within the
    /// law's range; a contact that opened in this very step is open).
    template <class StillClosed = bool (*)(std::uint32_t)>
    void adopt(pair_topology& fresh, StillClosed still_closed = [](std::uint32_t) { return true; }) {
        // the next arrays' old contents are dead: a buffer too small is replaced, not grown (no
        // copy), with room for the list to grow a quarter (otherwise each build after a
        // spatial sort, whose remap leaves exact-size buffers, reallocated and faulted in the
        // histories: a fifth of settle10k's list builds)
        const std::size_t m = fresh.size();
        auto fit = [m](auto& v) {
            if (v.capacity() < m) {
                v.clear();
                v.shrink_to_fit();
                v.reserve(m + m / 4);
            }
        };
        fit(next_closed_);
        next_closed_.resize(m);  // zeroed row by row below, by the rows' threads
        if constexpr (Stored) {
            fit(next_state_);
            next_state_.resize(m);
        }
        if constexpr (Bridged) {
            fit(next_bridged_);
            fit(next_volume_);
            next_bridged_.assign(m, 0);
            next_volume_.assign(m, bridge_liquid{});
        }
        const std::size_t n = std::min(fresh.rows(), topo.rows());
        // entries of rows without an old row (particles added since the last build)
        std::fill(next_closed_.begin() + std::ptrdiff_t(n < fresh.rows() ? fresh.row[n] : m), next_closed_.end(), 0);
        // rows are independent: on the threads for large lists
        parallel_for(n, [&](std::size_t i) {
            std::fill(next_closed_.begin() + fresh.row[i], next_closed_.begin() + fresh.row[i + 1], 0);
            if constexpr (!Bridged) {
                const std::uint32_t b0 = fresh.row[i], be = fresh.row[i + 1];
                for (std::uint32_t a = topo.row[i]; a < topo.row[i + 1]; ++a) {
                    if (!closed[a]) continue;
                    const auto pa = topo.partner[a];
                    for (std::uint32_t b = b0; b < be; ++b)
                        if (fresh.partner[b] == pa) {
                            next_closed_[b] = std::uint8_t(still_closed(b));
                            if constexpr (Stored) next_state_[b] = state[a];
                            break;
                        }
                }
            } else {
                const std::uint32_t a0 = topo.row[i], ae = topo.row[i + 1];
                for (std::uint32_t b = fresh.row[i]; b < fresh.row[i + 1]; ++b) {
                    const auto pb = fresh.partner[b];
                    for (std::uint32_t a = a0; a < ae; ++a)
                        if (topo.partner[a] == pb) {
                            if (closed[a]) {
                                next_closed_[b] = std::uint8_t(still_closed(b));
                                if constexpr (Stored) next_state_[b] = state[a];
                            }
                            next_bridged_[b] = bridged[a];
                            next_volume_[b] = bridge_volume[a];
                            break;
                        }
                }
            }
        });
        closed.swap(next_closed_);
        if constexpr (Stored) state.swap(next_state_);
        if constexpr (Bridged) {
            bridged.swap(next_bridged_);
            bridge_volume.swap(next_volume_);
        }
        std::swap(topo, fresh);
    }

    /// Particle indices changed: where[old] is the new index (or removed_index). Closed entries
    /// are re-keyed (owner = smaller new index) so that adopt() can match them after the rebuild;
    /// open entries are dropped (the next build lists them again if they are still near).
    void remap(const std::vector<std::uint32_t>& where, std::size_t new_n) {
        const std::size_t old_n = topo.rows();
        if constexpr (!Bridged) {
            if (topo.image.empty() && use_threads(old_n) && use_threads(new_n)) return remap_on_threads(where, new_n);
        }
        std::vector<std::uint32_t> count(new_n + 1, 0);
        auto keep = [&](std::size_t i, std::uint32_t k) {
            bool held = closed[k];
            if constexpr (Bridged) held = held || bridged[k];
            return held && where[i] != removed_index && where[topo.partner[k]] != removed_index;
        };
        for (std::size_t i = 0; i < old_n; ++i)
            for (auto k = topo.row[i]; k < topo.row[i + 1]; ++k)
                if (keep(i, k)) ++count[std::min(where[i], where[topo.partner[k]]) + 1];
        for (std::size_t i = 0; i < new_n; ++i) count[i + 1] += count[i];
        pair_topology t;
        t.row = count;
        t.partner.resize(count[new_n]);
        const bool imaged = !topo.image.empty();
        if (imaged) t.image.resize(count[new_n]);
        // into the next buffers (their contents are dead), which then change places with the
        // current ones: both keep their capacity for the next builds
        auto& s = next_state_;
        auto& c = next_closed_;
        auto& br = next_bridged_;
        auto& bv = next_volume_;
        s.resize(Stored ? count[new_n] : 0);  // every slot is written below
        c.assign(count[new_n], 1);
        br.assign(Bridged ? count[new_n] : 0, 0);
        bv.assign(Bridged ? count[new_n] : 0, bridge_liquid{});
        std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
        for (std::size_t i = 0; i < old_n; ++i)
            for (auto k = topo.row[i]; k < topo.row[i + 1]; ++k) {
                if (!keep(i, k)) continue;
                const auto a = where[i], b = where[topo.partner[k]];
                const auto slot = fill[std::min(a, b)]++;
                t.partner[slot] = std::max(a, b);
                if (imaged) t.image[slot] = b < a ? std::uint8_t(26 - topo.image[k]) : topo.image[k];  // seen from the partner
                if constexpr (Stored) {
                    s[slot] = state[k];
                    if (b < a) s[slot].swap_sides();  // the partner owns the row now: j's history relative to i
                }
                c[slot] = closed[k];
                if constexpr (Bridged) {
                    br[slot] = bridged[k];
                    bv[slot] = bridge_volume[k];
                    if (b < a) std::swap(bv[slot].own, bv[slot].partner);  // the partner owns the row now
                }
            }
        // sort each row by partner (rows are short)
        for (std::size_t i = 0; i < new_n; ++i) {
            const auto b = t.row[i], e = t.row[i + 1];
            for (auto x = b + 1; x < e; ++x)
                for (auto y = x; y > b && t.partner[y - 1] > t.partner[y]; --y) {
                    std::swap(t.partner[y - 1], t.partner[y]);
                    if (imaged) std::swap(t.image[y - 1], t.image[y]);
                    if constexpr (Stored) std::swap(s[y - 1], s[y]);
                    std::swap(c[y - 1], c[y]);
                    if constexpr (Bridged) {
                        std::swap(br[y - 1], br[y]);
                        std::swap(bv[y - 1], bv[y]);
                    }
                }
        }
        topo = std::move(t);
        closed.swap(c);
        if constexpr (Stored) state.swap(s);
        if constexpr (Bridged) {
            bridged.swap(br);
            bridge_volume.swap(bv);
        }
    }

private:
    /// A closed entry on its way to its new row (remap_on_threads): the row, the partner, the
    /// old entry, whether the partner owns the row now.
    struct moved_entry {
        std::uint32_t row, partner, from;
        bool swapped;
    };

    /// remap() on the threads, for a list without images or bridges: thread t sends the
    /// closed entries of its old rows to the thread that owns each one's new row
    /// (part_begin(new_n, u, k)); after a barrier each thread counts its rows' entries,
    /// places them in the order the serial remap gives (old row by old row, then each row
    /// sorted by partner: the partners of a row are distinct, so the order is the same) and
    /// writes their histories, so that each range's lines end on its own core (a serial
    /// remap: 360 us of each sort on settle10k, on one thread while the other waited).
    void remap_on_threads(const std::vector<std::uint32_t>& where, std::size_t new_n) {
        const std::size_t old_n = topo.rows();
        const std::size_t nt = std::size_t(max_threads());
        if (remap_slots_.size() < nt) remap_slots_.resize(nt);
        pair_topology t;
        t.row.resize(new_n + 1);
        auto& s = next_state_;
        auto& c = next_closed_;
        std::vector<std::size_t> first(nt + 1);
        for (std::size_t u = 0; u <= nt; ++u) first[u] = part_begin(new_n, u, nt);
        parallel_region([&](std::size_t id, std::size_t k) {
            if (k != nt) first = {0, new_n};  // (a pass inside another runs on its caller alone)
            auto& out = remap_slots_[id].value.to;
            out.resize(k);
            for (auto& v : out) v.clear();
            const std::size_t i0 = part_begin(old_n, id, k), i1 = part_begin(old_n, id + 1, k);
            for (std::size_t i = i0; i < i1; ++i)
                for (auto e = topo.row[i]; e < topo.row[i + 1]; ++e) {
                    if (!closed[e]) continue;
                    const auto a = where[i], b = where[topo.partner[e]];
                    if (a == removed_index || b == removed_index) continue;
                    const auto row = std::min(a, b);
                    std::size_t u = 0;  // the thread that owns the new row
                    while (u + 1 < k && row >= first[u + 1]) ++u;
                    out[u].push_back({row, std::max(a, b), std::uint32_t(e), b < a});
                }
            team_barrier();
            // this thread's new rows [lo, hi), their entries from [base, base + mine)
            const std::size_t lo = first[id], hi = first[id + 1];
            std::size_t base = 0, total = 0;
            for (std::size_t v = 0; v < k; ++v)
                for (std::size_t u = 0; u < k; ++u) {
                    const std::size_t m = remap_slots_[u].value.to[v].size();
                    if (v < id) base += m;
                    total += m;
                }
            // row[q + 1] for its rows q (row[lo] is the thread below's row[hi], or row[0])
            std::uint32_t* row = t.row.data();
            for (std::size_t q = lo; q < hi; ++q) row[q + 1] = 0;
            for (std::size_t u = 0; u < k; ++u)
                for (const auto& m : remap_slots_[u].value.to[id]) ++row[m.row + 1];
            if (id == 0) row[0] = 0;
            for (std::size_t q = lo, at = base; q < hi; ++q) row[q + 1] = std::uint32_t(at += row[q + 1]);
            team_barrier();
            if (id == 0) {
                t.partner.resize(total);
                if constexpr (Stored) s.resize(total);  // every slot is written below
                c.assign(total, 1);
            }
            team_barrier();
            auto& fill = remap_slots_[id].value.fill;
            fill.assign(row + lo, row + hi);  // (row[lo] final since the barrier)
            for (std::size_t u = 0; u < k; ++u)
                for (const auto& m : remap_slots_[u].value.to[id]) {
                    const auto slot = fill[m.row - lo]++;
                    t.partner[slot] = m.partner;
                    if constexpr (Stored) {
                        s[slot] = state[m.from];
                        if (m.swapped) s[slot].swap_sides();  // the partner owns the row now
                    }
                }
            // sort each row by partner (rows are short)
            for (std::size_t q = lo; q < hi; ++q)
                for (auto x = row[q] + 1; x < row[q + 1]; ++x)
                    for (auto y = x; y > row[q] && t.partner[y - 1] > t.partner[y]; --y) {
                        std::swap(t.partner[y - 1], t.partner[y]);
                        if constexpr (Stored) std::swap(s[y - 1], s[y]);
                    }
        });
        topo = std::move(t);
        closed.swap(c);
        if constexpr (Stored) state.swap(s);
    }

    struct remap_slot {
        std::vector<std::vector<moved_entry>> to;
        std::vector<std::uint32_t> fill;
    };

    std::vector<std::uint8_t> next_closed_;
    uninitialized_vector<State> next_state_;
    std::vector<std::uint8_t> next_bridged_;
    std::vector<bridge_liquid> next_volume_;
    std::vector<thread_slot<remap_slot>> remap_slots_;
};

/// Particle-wall candidates of one wall: particles near it at the last build (ascending), with
/// the same closed flag and history per entry as pair_list.
template <class State, bool Stored, bool Bridged = false>
struct wall_list {
    std::vector<std::uint32_t> particle;
    std::vector<std::uint8_t> closed;
    uninitialized_vector<State> state;  ///< an open entry's is undefined (uninitialized_allocator)
    std::vector<std::uint8_t> bridged;  ///< a liquid bridge to the wall (when Bridged)
    std::vector<double> bridge_volume;  ///< the liquid that bridge holds (m^3, when Bridged)

    /// Replace the candidates by `fresh` (ascending), carrying flags and histories over.
    void adopt(std::vector<std::uint32_t>& fresh) {
        next_closed_.assign(fresh.size(), 0);
        if constexpr (Stored) next_state_.resize(fresh.size());
        if constexpr (Bridged) {
            next_bridged_.assign(fresh.size(), 0);
            next_volume_.assign(fresh.size(), 0.0);
        }
        std::size_t a = 0, b = 0;
        while (a < particle.size() && b < fresh.size()) {
            if (particle[a] == fresh[b]) {
                next_closed_[b] = closed[a];
                if constexpr (Bridged) {
                    next_bridged_[b] = bridged[a];
                    next_volume_[b] = bridge_volume[a];
                }
                if constexpr (Stored)
                    if (closed[a]) next_state_[b] = state[a];
                ++a;
                ++b;
            } else if (particle[a] < fresh[b]) {
                ++a;
            } else {
                ++b;
            }
        }
        closed.swap(next_closed_);
        if constexpr (Stored) state.swap(next_state_);
        if constexpr (Bridged) {
            bridged.swap(next_bridged_);
            bridge_volume.swap(next_volume_);
        }
        particle.swap(fresh);
    }

    /// A candidate with a larger index than every listed one (a particle just appended).
    void append(std::uint32_t i) {
        particle.push_back(i);
        closed.push_back(0);
        if constexpr (Stored) state.emplace_back();
        if constexpr (Bridged) {
            bridged.push_back(0);
            bridge_volume.push_back(0.0);
        }
    }

    /// Particle indices changed (see pair_list::remap); closed entries are kept, re-sorted.
    void remap(const std::vector<std::uint32_t>& where) {
        std::vector<std::pair<std::uint32_t, std::size_t>> kept;
        for (std::size_t k = 0; k < particle.size(); ++k) {
            bool held = closed[k];
            if constexpr (Bridged) held = held || bridged[k];
            if (held && where[particle[k]] != removed_index) kept.push_back({where[particle[k]], k});
        }
        std::sort(kept.begin(), kept.end());
        std::vector<std::uint32_t> p(kept.size());
        uninitialized_vector<State> s(Stored ? kept.size() : 0);
        std::vector<std::uint8_t> c(kept.size()), br(Bridged ? kept.size() : 0);
        std::vector<double> bv(Bridged ? kept.size() : 0);
        for (std::size_t q = 0; q < kept.size(); ++q) {
            p[q] = kept[q].first;
            if constexpr (Stored) s[q] = state[kept[q].second];
            c[q] = closed[kept[q].second];
            if constexpr (Bridged) {
                br[q] = bridged[kept[q].second];
                bv[q] = bridge_volume[kept[q].second];
            }
        }
        particle.swap(p);
        closed.swap(c);
        if constexpr (Stored) state.swap(s);
        if constexpr (Bridged) {
            bridged.swap(br);
            bridge_volume.swap(bv);
        }
    }

private:
    std::vector<std::uint8_t> next_closed_;
    uninitialized_vector<State> next_state_;
    std::vector<std::uint8_t> next_bridged_;
    std::vector<double> next_volume_;
};

}  // namespace wetdem
