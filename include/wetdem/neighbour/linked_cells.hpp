// Linked cells: particles binned on a uniform grid of cell size >= the largest cutoff, pairs
// searched in the 27 surrounding cells. O(N) per build; rebuilt every step on its own.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "../config.hpp"
#include "../core/fields.hpp"
#include "../core/parallel.hpp"
#include "../core/pair_list.hpp"
#include "../core/type_list.hpp"
#include "brute_force.hpp"

namespace wetdem::neighbour {

struct linked_cells : rebuilt_every_step {
    static constexpr const char* name = "linked_cells";

    template <class Store>
    void build(const Store& s, double extra, pair_topology& out) {
        bin(s, extra);
        find_pairs(s, extra, out);
    }

    /// Bins the particles; afterwards cell_of[i] is the cell of particle i and cell_start /
    /// sorted list the particles of each cell in ascending index order.
    template <class Store>
    void bin(const Store& s, double extra) {
        using T = typename Store::real;
        const auto* x = s.template data<field::position>();
        const auto* r = s.template data<field::radius>();
        const std::size_t n = s.size();
        // the loops that read the particles run on the threads, each over its range (a serial
        // one would read every line the other threads' advance wrote); the counting sort reads
        // only cell_of
        const bool threaded = use_threads(n);
        vec3<T> lo = vec3<T>::Constant(std::numeric_limits<T>::max());
        vec3<T> hi = vec3<T>::Constant(std::numeric_limits<T>::lowest());
        T rmax = 0;
        auto bounds = [&](std::size_t i0, std::size_t i1, vec3<T>& l, vec3<T>& h, T& rm) {
            for (std::size_t i = i0; i < i1; ++i) {
                l = l.cwiseMin(x[i]);
                h = h.cwiseMax(x[i]);
                rm = std::max(rm, r[i]);
            }
        };
        if (threaded) {
            // per thread: lo, hi and rmax, in double (exact for float too)
            extents_.resize(std::size_t(max_threads()));
            std::size_t used = 1;
            parallel_region([&](std::size_t t, std::size_t k) {
                if (t == 0) used = k;
                vec3<T> l = lo, h = hi;
                T rm = 0;
                bounds(part_begin(n, t, k), part_begin(n, t + 1, k), l, h, rm);
                auto& e = extents_[t].value;
                for (int d = 0; d < 3; ++d) {
                    e[std::size_t(d)] = double(l[d]);
                    e[std::size_t(d) + 3] = double(h[d]);
                }
                e[6] = double(rm);
            });
            for (std::size_t t = 0; t < used; ++t) {
                const auto& e = extents_[t].value;
                for (int d = 0; d < 3; ++d) {
                    lo[d] = std::min(lo[d], T(e[std::size_t(d)]));
                    hi[d] = std::max(hi[d], T(e[std::size_t(d) + 3]));
                }
                rmax = std::max(rmax, T(e[6]));
            }
        } else {
            bounds(0, n, lo, hi, rmax);
        }
        if (n == 0) lo = hi = vec3<T>::Zero();
        double h = 2.0 * double(rmax) + extra;
        if (!(h > 0)) h = 1.0;
        // cap the grid at a few cells per particle (a far-flung particle must not explode it)
        const double cap = std::max<double>(64.0, 4.0 * double(n));
        for (;;) {
            for (int d = 0; d < 3; ++d)
                dims_[d] = std::int64_t(std::floor((double(hi[d]) - double(lo[d])) / h)) + 1;
            if (double(dims_[0]) * double(dims_[1]) * double(dims_[2]) <= cap) break;
            h *= 1.25;
        }
        for (int d = 0; d < 3; ++d) origin_[d] = double(lo[d]);
        inv_h_ = 1.0 / h;
        const std::size_t cells = std::size_t(dims_[0] * dims_[1] * dims_[2]);
        cell_of.resize(n);
        cell_start.assign(cells + 1, 0);
        std::uint32_t* cell = cell_of.data();
        parallel_for(n, [&](std::size_t i) { cell[i] = std::uint32_t(cell_index(x[i])); });
        for (std::size_t i = 0; i < n; ++i) ++cell_start[cell[i] + 1];
        for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
        sorted.resize(n);
        fill_.assign(cell_start.begin(), cell_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) sorted[fill_[cell_of[i]]++] = std::uint32_t(i);
        // positions and radii in the sorted order: the pair search reads them contiguously
        auto& cols = sorted_of<T>();
        cols.x.resize(n);
        cols.r.resize(n);
        vec3<T>* xs = cols.x.data();
        T* rs = cols.r.data();
        const std::uint32_t* order = sorted.data();
        parallel_for(n, [=](std::size_t k) {
            xs[k] = x[order[k]];
            rs[k] = r[order[k]];
        });
    }

    /// Half list of the binned particles; rows in contiguous blocks per thread, concatenated
    /// in order (the same list for any thread count).
    template <class Store>
    void find_pairs(const Store& s, double extra, pair_topology& out) {
        const std::size_t n = s.size();
        out.clear(n);
        const int nt = use_threads(n) ? max_threads() : 1;
        if (nt == 1) {
            rows(s, extra, 0, n, out.row.data(), out.partner, buf_);
            return;
        }
        parts_.resize(std::size_t(nt));
        parallel_region([&](std::size_t t, std::size_t k) {
            const std::size_t lo = part_begin(n, t, k), hi = part_begin(n, t + 1, k);
            auto& mine = parts_[t].value;
            mine.part.clear();
            rows(s, extra, lo, hi, out.row.data(), mine.part, mine.buf);
            team_barrier();
            // row[] holds per-block offsets: each thread shifts its block by the entries before
            // it (one thread shifting them all read every line the others had written)
            std::uint32_t base = 0, total = 0;
            for (std::size_t u = 0; u < k; ++u) {
                const auto size = std::uint32_t(parts_[u].value.part.size());
                if (u < t) base += size;
                total += size;
            }
            for (std::size_t i = lo + 1; i <= hi; ++i) out.row[i] += base;
            if (t == 0) out.partner.resize(total);
            team_barrier();
            std::copy(mine.part.begin(), mine.part.end(), out.partner.begin() + base);
        });
    }

    std::vector<std::uint32_t> cell_of, cell_start, sorted;

private:
    /// Rows [lo, hi): partners appended to `part`; row[i + 1] = entries of rows lo..i in `part`.
    template <class Store>
    void rows(const Store& s, double extra, std::size_t lo, std::size_t hi, std::uint32_t* row,
              std::vector<std::uint32_t>& part, std::vector<std::uint32_t>& buf) const {
        using T = typename Store::real;
        const auto* x = s.template data<field::position>();
        const auto* r = s.template data<field::radius>();
        const vec3<T>* xs = sorted_of<T>().x.data();
        const T* rs = sorted_of<T>().r.data();
        const T e = T(extra);
        for (std::size_t i = lo; i < hi; ++i) {
            std::size_t m = 0;  // partners found in this row (buf[0, m))
            const std::int64_t c = cell_of[i];
            const std::int64_t cx = c % dims_[0], cy = (c / dims_[0]) % dims_[1],
                               cz = c / (dims_[0] * dims_[1]);
            const vec3<T> xi = x[i];
            const T ri = r[i] + e;
            for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0);
                 z <= std::min(cz + 1, dims_[2] - 1); ++z)
                for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0);
                     y <= std::min(cy + 1, dims_[1] - 1); ++y) {
                    const std::int64_t rowc = (z * dims_[1] + y) * dims_[0];
                    const std::int64_t x0 = std::max<std::int64_t>(cx - 1, 0);
                    const std::int64_t x1 = std::min(cx + 1, dims_[0] - 1);
                    // cells x0..x1 of this row are contiguous in the sorted list; every
                    // candidate writes its slot, the count advances for a partner (branch-free)
                    const std::size_t k0 = cell_start[std::size_t(rowc + x0)], k1 = cell_start[std::size_t(rowc + x1 + 1)];
                    if (buf.size() < m + (k1 - k0)) buf.resize(2 * (m + (k1 - k0)));
                    std::uint32_t* out = buf.data();
                    for (std::size_t k = k0; k < k1; ++k) {
                        const std::uint32_t j = sorted[k];
                        const T cut = ri + rs[k];
                        out[m] = j;
                        m += (j > i) & ((xi - xs[k]).squaredNorm() < cut * cut);
                    }
                }
            part.insert(part.end(), buf.begin(), buf.begin() + std::ptrdiff_t(m));
            row[i + 1] = std::uint32_t(part.size());
        }
    }

    template <class V>
    std::size_t cell_index(const V& p) const {
        std::int64_t idx[3];
        for (int d = 0; d < 3; ++d) {
            auto v = std::int64_t((double(p[d]) - origin_[d]) * inv_h_);
            idx[d] = std::clamp<std::int64_t>(v, 0, dims_[d] - 1);
        }
        return std::size_t((idx[2] * dims_[1] + idx[1]) * dims_[0] + idx[0]);
    }

    std::int64_t dims_[3]{1, 1, 1};
    double origin_[3]{0, 0, 0};
    double inv_h_ = 1.0;
    std::vector<std::uint32_t> fill_, buf_;
    /// Positions and radii in the sorted order, in the scene's precision.
    template <class T>
    struct sorted_columns {
        std::vector<vec3<T>> x;
        std::vector<T> r;
    };
    sorted_columns<double> sorted_d_;
    sorted_columns<float> sorted_f_;
    template <class T>
    sorted_columns<T>& sorted_of() {
        if constexpr (std::is_same_v<T, float>) return sorted_f_;
        else return sorted_d_;
    }
    template <class T>
    const sorted_columns<T>& sorted_of() const {
        if constexpr (std::is_same_v<T, float>) return sorted_f_;
        else return sorted_d_;
    }
    struct thread_rows {
        std::vector<std::uint32_t> part, buf;  ///< a block's partners, one row's scratch
    };
    std::vector<thread_slot<thread_rows>> parts_;
    std::vector<thread_slot<std::array<double, 7>>> extents_;  ///< bin(): each thread's lo, hi, rmax
};

}  // namespace wetdem::neighbour
