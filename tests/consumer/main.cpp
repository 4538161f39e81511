// Downstream use: a sphere dropped on a floor comes to rest at the Hertz overlap m g = k d^(3/2).
#include <cmath>
#include <cstdio>
#include <wetdem/wetdem.hpp>

int main() {
    using namespace wetdem;
    using namespace wetdem::units;
    scene<contact::hertz_mindlin<>, integrate::velocity_verlet<>> s;
    const auto m = s.add_material({2500.0 * kilograms_per_cubic_metre, 1.0e7 * pascals, 0.3, "glass"});
    s.set_default_interaction({.restitution = 0.3, .friction = 0.5});
    s.add_wall(geometry::plane{xyz(0, 0, 0) * metres, xyz(0, 0, 1)}, m);
    s.add_particle({xyz(0, 0, 1.5e-3) * metres, 1e-3 * metres, m});
    s.set_gravity(xyz(0, 0, -9.81) * metres_per_second_squared);
    s.set_time_step(5e-6 * seconds);
    s.run(40000);
    const double r = 1e-3, mass = 2500 * 4.0 / 3.0 * M_PI * r * r * r;
    const double e_star = 1e7 / (2 * (1 - 0.09));
    const double d = std::pow(mass * 9.81 / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
    const double z = s.particles().column<field::position>()[0][2];
    std::printf("rest height %.9g expected %.9g\n", z, r - d);
    return std::abs(z - (r - d)) < 1e-3 * d ? 0 : 1;
}
