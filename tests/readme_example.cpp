// The README's example, compiled and run as a test so that the front page stays true.
#include <cstdio>
#include <filesystem>
#include <wetdem/wetdem.hpp>
using namespace wetdem;
using namespace wetdem::units;

int main() {
    scene<precision<double>, contact::hertz_mindlin<>, integrate::velocity_verlet<>,
          neighbour::verlet_list<>> s;
    const auto glass = s.add_material({.density = 2500.0 * kilograms_per_cubic_metre,
                                       .youngs_modulus = 1.0e7 * pascals, .poisson_ratio = 0.3});
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    s.add_wall(geometry::plane{xyz(0, 0, 0) * metres, xyz(0, 0, 1)}, glass);
    s.add_particle({.position = xyz(0, 0, 0.01) * metres, .radius = 1e-3 * metres, .material = glass});
    s.set_gravity(xyz(0, 0, -9.81) * metres_per_second_squared);
    s.set_time_step(5e-6 * seconds);   // above the stability limit this throws
    s.run(20000);
    const auto out = std::filesystem::temp_directory_path() / "wetdem_readme_sphere.vtu";
    io::write_vtu(out, s.particles());
    // dropped from 9 mm above the floor it bounces and ends below its start height
    const double z = s.particles().column<field::position>()[0][2];
    std::printf("height after 0.1 s: %g m\n", z);
    return (z < 0.01 && z > 0.0009 && std::filesystem::file_size(out) > 0) ? 0 : 1;
}
