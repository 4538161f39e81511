// A velocity given where a position belongs (wall motion centre) must not compile.
#include <wetdem/wetdem.hpp>

int main() {
    using namespace wetdem::units;
    wetdem::geometry::rigid_motion m;
#ifdef SHOULD_FAIL
    m.centre = xyz(0, 0, 1) * metres_per_second;
#else
    m.centre = xyz(0, 0, 1) * metres;
#endif
    return m.centre.z().value() > 0 ? 0 : 1;
}
