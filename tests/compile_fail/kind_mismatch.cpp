// Same dimension, different kind: a surface tension is not a spring stiffness (both N/m).
#include <wetdem/wetdem.hpp>

int main() {
    using namespace wetdem::units;
    wetdem::interaction p;
    const surface_tension gamma = 0.072 * newtons_per_metre;
#ifdef SHOULD_FAIL
    p.normal_stiffness = gamma;
#else
    p.normal_stiffness = 1.0e5 * newtons_per_metre;
#endif
    return gamma.si() > 0 && p.normal_stiffness ? 0 : 1;
}
