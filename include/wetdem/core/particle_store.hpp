// Particle storage as structure of arrays: one contiguous std::vector per field (on
// column_allocator: large columns on huge pages). Vector fields are packed xyz triples (one
// cache line holds a neighbour's whole position).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "column_allocator.hpp"
#include "fields.hpp"
#include "parallel.hpp"
#include "type_list.hpp"

namespace wetdem {

template <class T, class FieldList>
class particle_store;

template <class T, class... Fields>
class particle_store<T, meta::type_list<Fields...>> {
public:
    using real = T;
    using fields = meta::type_list<Fields...>;

    template <class F>
    static constexpr bool has = meta::contains_v<F, fields>;

    template <class F>
    using value_type = typename F::template type<T>;

    std::size_t size() const noexcept { return n_; }
    bool empty() const noexcept { return n_ == 0; }

    template <class F>
    column_vector<value_type<F>>& column() noexcept {
        static_assert(has<F>, "this scene does not store the requested field");
        return std::get<meta::index_of<F, Fields...>::value>(cols_);
    }
    template <class F>
    const column_vector<value_type<F>>& column() const noexcept {
        static_assert(has<F>, "this scene does not store the requested field");
        return std::get<meta::index_of<F, Fields...>::value>(cols_);
    }
    template <class F>
    value_type<F>* data() noexcept {
        return column<F>().data();
    }
    template <class F>
    const value_type<F>* data() const noexcept {
        return column<F>().data();
    }
    template <class F>
    std::span<const value_type<F>> view() const noexcept {
        return {column<F>().data(), n_};
    }

    /// Appends one default-initialised particle and returns its index.
    std::size_t append() {
        (column<Fields>().emplace_back(zero<Fields>()), ...);
        return n_++;
    }

    void reserve(std::size_t n) { (column<Fields>().reserve(n), ...); }

    /// Calls f(F{}, column<F>()) for every field F in the order of the field list (checkpoints,
    /// generic writers).
    template <class Fn>
    void for_each_column(Fn&& f) {
        (f(Fields{}, column<Fields>()), ...);
    }
    template <class Fn>
    void for_each_column(Fn&& f) const {
        (f(Fields{}, column<Fields>()), ...);
    }
    /// Sets the number of particles; every column is resized with it (new entries are
    /// default-initialised). For loaders that then fill the columns.
    void resize(std::size_t n) {
        (column<Fields>().resize(n, zero<Fields>()), ...);
        n_ = n;
    }

    /// Reorders every column: new[i] = old[order[i]]. order may be shorter than size() (the rest
    /// is dropped), which is how particles are removed. On the threads for a large store
    /// (use_threads): thread t writes the places [part_begin(m, t, k), part_begin(m, t + 1, k))
    /// of every column, the particles its passes own, so that their lines end in its core's
    /// cache (a serial gather left them all in one core's: settle10k, two threads, a list
    /// sort every tenth build).
    void gather(const std::vector<std::uint32_t>& order) {
        const std::size_t m = order.size();
        if (use_threads(m) && (std::is_trivially_copyable_v<value_type<Fields>> && ...) &&
            ((alignof(value_type<Fields>) <= alignof(std::max_align_t)) && ...)) {
            return gather_on_threads(order);
        }
        (gather_one<Fields>(order), ...);
        n_ = m;
    }

private:
    template <class F>
    static value_type<F> zero() {
        if constexpr (std::is_arithmetic_v<value_type<F>>)
            return value_type<F>(0);
        else if constexpr (requires { value_type<F>::Zero(); })
            return value_type<F>::Zero();
        else
            return value_type<F>{};  // aggregates (std::array columns): value-initialised
    }
    template <class F>
    static std::size_t words_of(std::size_t m) noexcept {
        return (m * sizeof(value_type<F>) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
    }
    /// gather() on the threads: column q's new values go to half q % 2 of the scratch buffer and,
    /// after a barrier, back into the column, each thread its own places. A thread writes half
    /// q % 2 again (column q + 2) only after the next barrier, which every thread passes once
    /// it has copied column q back; so one barrier a column.
    void gather_on_threads(const std::vector<std::uint32_t>& order) {
        const std::size_t m = order.size();
        std::size_t words = 0;
        ((words = std::max(words, words_of<Fields>(m))), ...);
        if (scratch_.size() < 2 * words) scratch_.resize(2 * words);
        parallel_region([&](std::size_t t, std::size_t k) {
            const std::size_t lo = part_begin(m, t, k), hi = part_begin(m, t + 1, k);
            std::size_t q = 0;
            auto one = [&]<class F>(F) {
                using V = value_type<F>;
                V* half = reinterpret_cast<V*>(scratch_.data() + (q++ % 2) * words);
                V* c = column<F>().data();
                for (std::size_t i = lo; i < hi; ++i) half[i] = c[order[i]];
                team_barrier();
                std::copy(half + lo, half + hi, c + lo);
            };
            (one(Fields{}), ...);
        });
        (column<Fields>().resize(m), ...);  // not longer than before: no reallocation
        n_ = m;
    }

    /// new[i] = old[order[i]] in the column's own memory: the old values are copied to one
    /// scratch buffer shared by the columns and kept between calls. (A new column per field
    /// and sort cost a fresh huge page per column, its zeroing and the unmapping of the old
    /// one, whose TLB shootdown stops the other threads.)
    template <class F>
    void gather_one(const std::vector<std::uint32_t>& order) {
        using V = value_type<F>;
        auto& c = column<F>();
        if constexpr (std::is_trivially_copyable_v<V> && alignof(V) <= alignof(std::max_align_t)) {
            const std::size_t words = (c.size() * sizeof(V) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
            if (scratch_.size() < words) scratch_.resize(words);
            std::memcpy(static_cast<void*>(scratch_.data()), static_cast<const void*>(c.data()), c.size() * sizeof(V));
            const V* old = reinterpret_cast<const V*>(scratch_.data());
            c.resize(order.size());
            for (std::size_t i = 0; i < order.size(); ++i) c[i] = old[order[i]];
        } else {
            column_vector<V> out(order.size());
            for (std::size_t i = 0; i < order.size(); ++i) out[i] = c[order[i]];
            c.swap(out);
        }
    }

    std::tuple<column_vector<typename Fields::template type<T>>...> cols_;
    std::size_t n_ = 0;
    std::vector<std::max_align_t> scratch_;  ///< gather_one's copy of a column (two halves on the threads)
};

}  // namespace wetdem
