// A tangential slot with history must say how its state changes when a spatial sort puts the
// pair's particles in the other order (swap_sides, see pair_list::remap): without it a scene
// using the slot does not build.
#include <wetdem/wetdem.hpp>

namespace {
/// A plain tangential spring without a Coulomb limit (enough to carry a history).
struct plain_spring {
    static constexpr bool active = true;
    template <class T>
    struct state {
        wetdem::vec3<T> spring = wetdem::vec3<T>::Zero();
#ifndef SHOULD_FAIL
        void swap_sides() noexcept { spring = -spring; }
#endif
    };
    template <class T>
    struct coefficients {
        T kt_ratio;
    };
    template <class T, class Normal>
    static coefficients<T> compile(const wetdem::pair_elastic&, const wetdem::interaction&) {
        return {T(0.5)};
    }
    template <class T>
    static wetdem::vec3<T> force(const wetdem::vec3<T>&, const wetdem::vec3<T>& vt, const wetdem::vec3<T>&,
                                 const wetdem::contact::normal_response<T>& nr, const coefficients<T>& c,
                                 state<T>& s, T dt) noexcept {
        s.spring += vt * dt;
        return -(c.kt_ratio * nr.stiffness) * s.spring;
    }
};
}  // namespace

int main() {
    using law = wetdem::contact::model<wetdem::contact::normal::hertz, plain_spring>;
    wetdem::scene<law, wetdem::neighbour::verlet_list<>> s;
    s.run(1);  // instantiates the list's remap, which turns each history with swap_sides()
    return int(s.size());
}
