// Candidate pairs as a half list in CSR form: row i holds partners j > i in ascending order,
// with each entry's contact history stored alongside (contiguous, no per-contact allocation).
// On a rebuild the history of every pair present in both lists is carried over; on reordering
// or removal of particles the list is remapped first.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace wetdem {

/// Topology only: what a neighbour search produces.
struct pair_topology {
    std::vector<std::uint32_t> row;      ///< size n + 1
    std::vector<std::uint32_t> partner;  ///< size m, partner > owner, ascending per row

    std::size_t rows() const noexcept { return row.empty() ? 0 : row.size() - 1; }
    std::size_t size() const noexcept { return partner.size(); }
    void clear(std::size_t n) {
        row.assign(n + 1, 0);
        partner.clear();
    }
};

inline constexpr std::uint32_t removed_index = std::numeric_limits<std::uint32_t>::max();

template <class State, bool Stored>
class pair_list {
public:
    pair_topology topo;
    std::vector<State> state;  ///< aligned with topo.partner when Stored

    /// Transposed index for the gather pass of threaded force loops: for particle j, the list
    /// entries k with partner[k] == j, ascending.
    std::vector<std::uint32_t> trow, tentry;

    std::size_t size() const noexcept { return topo.size(); }

    /// Replace the topology by a freshly built one and carry histories over by (i, j); `fresh`
    /// gets the old topology back (its buffers are reused by the next build).
    void adopt(pair_topology& fresh) {
        if constexpr (Stored) {
            std::vector<State>& next = spare_;
            next.assign(fresh.size(), State{});
            const std::size_t n = std::min(fresh.rows(), topo.rows());
            for (std::size_t i = 0; i < n; ++i) {
                std::uint32_t a = topo.row[i], ae = topo.row[i + 1];
                std::uint32_t b = fresh.row[i], be = fresh.row[i + 1];
                while (a < ae && b < be) {
                    const auto pa = topo.partner[a], pb = fresh.partner[b];
                    if (pa == pb) next[b++] = state[a++];
                    else if (pa < pb) ++a;
                    else ++b;
                }
            }
            state.swap(next);
        }
        std::swap(topo, fresh);
        trow.clear();
        tentry.clear();
    }

    /// Particle indices changed: where[old] is the new index (or removed_index). Entries are
    /// re-keyed (owner = smaller new index) so that adopt() can match them after the rebuild.
    void remap(const std::vector<std::uint32_t>& where, std::size_t new_n) {
        const std::size_t old_n = topo.rows();
        std::vector<std::uint32_t> count(new_n + 1, 0);
        for (std::size_t i = 0; i < old_n; ++i)
            for (auto k = topo.row[i]; k < topo.row[i + 1]; ++k) {
                const auto a = where[i], b = where[topo.partner[k]];
                if (a == removed_index || b == removed_index) continue;
                ++count[std::min(a, b) + 1];
            }
        for (std::size_t i = 0; i < new_n; ++i) count[i + 1] += count[i];
        pair_topology t;
        t.row = count;
        t.partner.resize(count[new_n]);
        std::vector<State> s(Stored ? count[new_n] : 0);
        std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
        for (std::size_t i = 0; i < old_n; ++i)
            for (auto k = topo.row[i]; k < topo.row[i + 1]; ++k) {
                const auto a = where[i], b = where[topo.partner[k]];
                if (a == removed_index || b == removed_index) continue;
                const auto o = std::min(a, b);
                const auto slot = fill[o]++;
                t.partner[slot] = std::max(a, b);
                if constexpr (Stored) s[slot] = state[k];
            }
        // sort each row by partner (rows are short)
        for (std::size_t i = 0; i < new_n; ++i) {
            const auto b = t.row[i], e = t.row[i + 1];
            for (auto x = b + 1; x < e; ++x)
                for (auto y = x; y > b && t.partner[y - 1] > t.partner[y]; --y) {
                    std::swap(t.partner[y - 1], t.partner[y]);
                    if constexpr (Stored) std::swap(s[y - 1], s[y]);
                }
        }
        topo = std::move(t);
        if constexpr (Stored) state.swap(s);
        trow.clear();
        tentry.clear();
    }

    void build_transpose(std::size_t n) {
        trow.assign(n + 1, 0);
        for (auto j : topo.partner) ++trow[j + 1];
        for (std::size_t j = 0; j < n; ++j) trow[j + 1] += trow[j];
        tentry.resize(topo.size());
        std::vector<std::uint32_t> fill(trow.begin(), trow.end() - 1);
        for (std::size_t i = 0; i < topo.rows(); ++i)
            for (auto k = topo.row[i]; k < topo.row[i + 1]; ++k) tentry[fill[topo.partner[k]]++] = k;
    }

private:
    std::vector<State> spare_;
};

}  // namespace wetdem
