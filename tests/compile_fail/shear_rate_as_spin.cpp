// A shear rate (1/s) is not an angular velocity (rad/s): the Lees-Edwards box refuses a spin.
#include <wetdem/wetdem.hpp>

int main() {
    namespace u = wetdem::units;
    wetdem::scene<wetdem::contact::hertz_mindlin<>, wetdem::boundary::lees_edwards> s;
#ifdef SHOULD_FAIL
    s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(1, 1, 1) * u::metres, 10.0 * u::radians_per_second);
#else
    s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(1, 1, 1) * u::metres, 10.0 * u::per_second);
#endif
    return s.box().shear_rate > 0 ? 0 : 1;
}
