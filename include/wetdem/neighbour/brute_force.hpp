// All pairs, O(N^2): the reference every other search is tested against.
#pragma once

#include <cstdint>

#include "../core/fields.hpp"
#include "../core/pair_list.hpp"
#include "../core/type_list.hpp"

namespace wetdem {
struct neighbour_search_tag {};
}  // namespace wetdem

namespace wetdem::neighbour {

/// What a search without a skin shares: no extra fields, rebuilt every step.
struct rebuilt_every_step {
    using category = neighbour_search_tag;
    using fields = meta::type_list<>;
    static constexpr bool every_step = true;
    double skin() const noexcept { return 0.0; }
};

/// Lists every pair (i < j) with |x_i - x_j| < r_i + r_j + extra; rebuilt every step.
struct brute_force : rebuilt_every_step {
    static constexpr const char* name = "brute_force";

    template <class Store>
    void build(const Store& s, double extra, pair_topology& out) {
        using T = typename Store::real;
        const auto* x = s.template data<field::position>();
        const auto* r = s.template data<field::radius>();
        const std::size_t n = s.size();
        out.clear(n);
        const T e = T(extra);
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = i + 1; j < n; ++j) {
                const T c = r[i] + r[j] + e;
                if ((x[i] - x[j]).squaredNorm() < c * c) out.partner.push_back(std::uint32_t(j));
            }
            out.row[i + 1] = std::uint32_t(out.partner.size());
        }
    }
};

}  // namespace wetdem::neighbour
