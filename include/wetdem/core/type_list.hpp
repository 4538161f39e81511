// Minimal compile-time type lists: a scene's columns are the union of what its policies declare.
#pragma once

#include <cstddef>
#include <type_traits>

namespace wetdem::meta {

template <class... Ts>
struct type_list {
    static constexpr std::size_t size = sizeof...(Ts);
};

template <class T, class List>
struct contains;
template <class T, class... Ts>
struct contains<T, type_list<Ts...>> : std::bool_constant<(std::is_same_v<T, Ts> || ...)> {};
template <class T, class List>
inline constexpr bool contains_v = contains<T, List>::value;

template <class List, class T>
struct push_unique;
template <class... Ts, class T>
struct push_unique<type_list<Ts...>, T> {
    using type = std::conditional_t<contains_v<T, type_list<Ts...>>, type_list<Ts...>,
                                    type_list<Ts..., T>>;
};

template <class Acc, class... Lists>
struct unite_impl;
template <class Acc>
struct unite_impl<Acc> {
    using type = Acc;
};
template <class Acc, class... Ts, class... Rest>
struct unite_impl<Acc, type_list<Ts...>, Rest...> {
    template <class A, class... Us>
    struct fold {
        using type = A;
    };
    template <class A, class U, class... Us>
    struct fold<A, U, Us...> {
        using type = typename fold<typename push_unique<A, U>::type, Us...>::type;
    };
    using type = typename unite_impl<typename fold<Acc, Ts...>::type, Rest...>::type;
};
/// Union of type lists, first occurrence order, no duplicates.
template <class... Lists>
using unite = typename unite_impl<type_list<>, Lists...>::type;

template <class T, class... Ts>
struct index_of;
template <class T, class... Ts>
struct index_of<T, T, Ts...> : std::integral_constant<std::size_t, 0> {};
template <class T, class U, class... Ts>
struct index_of<T, U, Ts...> : std::integral_constant<std::size_t, 1 + index_of<T, Ts...>::value> {};

}  // namespace wetdem::meta
