// A length where a Young's modulus belongs must not compile.
#include <wetdem/wetdem.hpp>

int main() {
    using namespace wetdem::units;
    wetdem::material m;
#ifdef SHOULD_FAIL
    m.youngs_modulus = 1.0e7 * metres;
#else
    m.youngs_modulus = 1.0e7 * pascals;
#endif
    return m.poisson_ratio > 0 ? 0 : 1;
}
