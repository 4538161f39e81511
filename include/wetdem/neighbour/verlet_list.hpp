// Verlet list with a skin over a base search: pairs within r_i + r_j + range + skin are listed
// and the list is rebuilt only when some particle has moved more than half the skin since the
// last build (the list then still holds every pair that can touch).
#pragma once

#include <algorithm>
#include <optional>

#include "../core/error.hpp"
#include "../core/fields.hpp"
#include "../core/parallel.hpp"
#include "../core/pair_list.hpp"
#include "../units/quantities.hpp"
#include "linked_cells.hpp"

namespace wetdem::neighbour {

template <class Base = linked_cells>
struct verlet_list {
    using category = neighbour_search_tag;
    using fields = meta::type_list<field::reference_position>;
    static constexpr const char* name = "verlet_list";

    verlet_list() = default;
    explicit verlet_list(units::length skin) { set_skin(skin); }

    void set_skin(units::length skin) { skin_ = check::positive("skin", units::si_value(skin)); }
    bool has_skin() const noexcept { return skin_.has_value(); }
    double skin() const noexcept { return skin_.value_or(0.0); }
    /// Used by the scene when the user gave no skin.
    void default_skin(double s) {
        if (!skin_) skin_ = s;
    }

    /// True when a particle moved more than (skin - growth)/2 since the last build; `growth` is
    /// how much the interaction range grew since then. NaN positions always trigger a rebuild.
    template <class Store>
    bool needs_rebuild(const Store& s, double growth) const {
        using T = typename Store::real;
        const auto* x = s.template data<field::position>();
        const auto* x0 = s.template data<field::reference_position>();
        const std::size_t n = s.size();
        const double half = 0.5 * (skin() - growth);
        if (!(half > 0)) return true;
        const T lim = T(half * half);
        const T worst = parallel_max<T>(n, [=](std::size_t i) { return (x[i] - x0[i]).squaredNorm(); });
        return !(worst <= lim);
    }

    template <class Store>
    void mark_built(Store& s) {
        auto& x0 = s.template column<field::reference_position>();
        const auto& x = s.template column<field::position>();
        std::copy(x.begin(), x.begin() + std::ptrdiff_t(s.size()), x0.begin());
    }

    template <class Store>
    void build(const Store& s, double extra, pair_topology& out) {
        base.build(s, extra + skin(), out);
    }

    Base base{};

private:
    std::optional<double> skin_{};
};

}  // namespace wetdem::neighbour
