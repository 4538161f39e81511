// Policy lookup and the concepts each policy category must satisfy. A scene lists policies in
// any order; each is found by its category tag, and a missing one takes its default.
#pragma once

#include <concepts>
#include <type_traits>

#include "../contact/model.hpp"
#include "../integrate/integrators.hpp"
#include "../neighbour/brute_force.hpp"
#include "../transfer/laws.hpp"

namespace wetdem {

struct precision_tag {};

/// Floating-point type of every hot array (float or double).
template <class T>
struct precision {
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>,
                  "wetdem::precision<T>: T must be float or double");
    using category = precision_tag;
    using type = T;
};

namespace detail {
template <class Tag, class Default, class... Ps>
struct find_policy {
    using type = Default;
};
template <class Tag, class Default, class P, class... Ps>
struct find_policy<Tag, Default, P, Ps...> {
    using type = std::conditional_t<std::is_same_v<typename P::category, Tag>, P,
                                    typename find_policy<Tag, Default, Ps...>::type>;
};
template <class P>
concept has_category = requires { typename P::category; };
template <class Tag, class... Ps>
inline constexpr int count_category = (0 + ... + int(std::is_same_v<typename Ps::category, Tag>));
}  // namespace detail

/// A contact law: a composed model (see contact/model.hpp) or anything of the same shape.
template <class L>
concept contact_law = std::same_as<typename L::category, contact_law_tag> && requires {
    { L::needs_rotation } -> std::convertible_to<bool>;
    { L::has_history } -> std::convertible_to<bool>;
    { L::interaction_range } -> std::convertible_to<double>;
    typename L::template state<double>;
    typename L::template coefficients<double>;
} && requires(const contact::pair_kinematics<double>& k,
              const typename L::template coefficients<double>& c,
              typename L::template state<double>& s) {
    { L::evaluate(k, c, s, 1.0) } -> std::same_as<contact::pair_force<double>>;
    s.swap_sides();  // the history when the pair's order changes (pair_list::remap)
};

template <class I>
concept integrator = std::same_as<typename I::category, integrator_tag> && requires {
    { I::rotating } -> std::convertible_to<bool>;
    { I::velocity_lag } -> std::convertible_to<double>;
    { I::deferrable_finish } -> std::convertible_to<bool>;
};

template <class S>
concept neighbour_search = std::same_as<typename S::category, neighbour_search_tag> &&
    std::default_initializable<S> && requires(const S& s) {
        typename S::fields;
        { S::every_step } -> std::convertible_to<bool>;
        { s.skin() } -> std::convertible_to<double>;
    };

/// A liquid transfer policy: transfer::none or transfer::moisture<K, Laws...>
/// (see transfer/laws.hpp): whether it is active, its constituents and its particle fields.
template <class T>
concept transfer_policy = std::same_as<typename T::category, transfer_tag> && requires {
    { T::active } -> std::convertible_to<bool>;
    { T::constituents } -> std::convertible_to<std::size_t>;
    typename T::fields;
};

}  // namespace wetdem
