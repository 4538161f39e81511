// Verlet list with a skin over a base search: pairs within r_i + r_j + range + skin are listed
// and the list is rebuilt only when some particle has moved more than half the skin since the
// last build (the list then still holds every pair that can touch).
#pragma once

#include <algorithm>
#include <optional>

#include "../core/error.hpp"
#include "../core/fields.hpp"
#include "../core/pair_list.hpp"
#include "../units/quantities.hpp"
#include "linked_cells.hpp"

namespace wetdem::neighbour {

template <class Base = linked_cells>
struct verlet_list {
    using category = neighbour_search_tag;
    /// The scene keeps the positions of the last build here and rebuilds once a particle has
    /// moved more than half the skin (or a wall's surface has, see scene::needs_rebuild).
    using fields = meta::type_list<field::reference_position>;
    static constexpr bool every_step = false;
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

    template <class Store>
    void build(const Store& s, double extra, pair_topology& out) {
        base.build(s, extra + skin(), out);
    }

    Base base{};

private:
    std::optional<double> skin_{};
};

}  // namespace wetdem::neighbour
