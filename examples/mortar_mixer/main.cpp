// mortar_mixer: cement and water in a standard mortar mixer (paper section 5, Figure 11).
//
// A 5 l bowl (examples/meshes/mortar_bowl.stl) holds simulated cement particles (each stands for
// grains of 10 micrometres); a flat beater (flat_beater.stl) turns on its own axis while that axis
// orbits the bowl (EN 196-1 low speed: 140 / 62 rpm). Water is added as particles above the bed;
// it spreads by the transfer laws of docs/liquid.md, moist particles stick by liquid bridges.
// Where the beater does not reach (the bottom of the bowl under its path) the cement stays drier.
//
// Outputs in --out DIR: mortar.pvd (VTU series coloured by liquid_volume, capacity,
// moisture_state), mixing.csv (time, dry fraction, coefficient of variation of the saturation over
// sample cells, Lacey index of the liquid in the mix, beater power and torque), histogram.csv (saturation at the end), slice.csv
// (particles in the slice |y| < 2 r: x, z, saturation) for the moisture map; a JSON summary on
// stdout. scripts/plot_mortar.py turns the CSVs into PNGs. A particle counts as dry below a tenth
// of its capacity. The beater is shrunk and lifted to leave a clearance of 2.6 r (the standard's
// 3 mm would crush the simulated grains); a lid closes the bowl.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <wetdem/analysis/mixing.hpp>
#include <wetdem/wetdem.hpp>

#include "../common/cli.hpp"
#include "../common/resume.hpp"
#include "mortar_mixer.hpp"

namespace {
const char* help = R"(usage: mortar_mixer [options]

  --out DIR          output folder (default mortar-output)
  --meshes DIR       folder of mortar_bowl.stl and flat_beater.stl (default: the source tree's)
  --radius R         simulated cement particle radius (m, default 3e-3)
  --fill H           height of the initial cement bed (m, default 0.03)
  --water F          water added, as a fraction of the cement's total capacity (default 0.6)
  --t-mix T          mixing time after the water starts (s, default 1.5; the paper: 60)
  --full             the paper's run: 60 s of mixing, r = 1.5 mm
  --frames N         VTU frames (default 20)
  --threads T        threads (default: all)
  --checkpoint FILE  write a checkpoint of the run to FILE at the end (and see --checkpoint-every)
  --checkpoint-every S
                     also every S seconds of simulated mixing time (replacing the last one)
  --stop-at T        stop once the simulated time reaches T s (needs --checkpoint): writes the
                     checkpoint and prints {"stopped_at", "steps", "checkpoint"} instead of the summary
  --resume FILE      continue the run a checkpoint holds, to the end: give the same --radius,
                     --fill, --water, --t-mix, --frames and --out; mixing.csv and the VTU series
                     are continued. The result is the uninterrupted run's, bit for bit, with the
                     same --threads

Prints progress with the time left on stderr and a JSON summary on stdout: particles, steps, dt,
dry_fraction (saturation < 0.1, at the end), dry_fraction_bottom (bottom 15 mm), dry_fraction_top,
saturation_cov, mean_power (W, while mixing), wall_seconds.
Checkpoints are written and resumed only during the mixing phase (after the settling).
)";
using namespace wetdem;
namespace u = wetdem::units;

/// Coefficient of variation of the saturation (liquid / capacity) over cubic cells of side `h`
/// holding at least 5 solid particles: the spread of the moisture (0 = evenly spread).
template <class Scene>
double saturation_cov(const Scene& s, double h) {
    const auto& p = s.particles();
    const auto& x = p.template column<field::position>();
    const auto& L = p.template column<field::liquid_volume>();
    const auto& cap = p.template column<field::capacity>();
    const auto& core = p.template column<field::core_radius>();
    std::map<std::tuple<int, int, int>, std::pair<double, int>> cells;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!(core[i] > 0) || !(cap[i] > 0)) continue;
        const auto key = std::tuple{int(std::floor(x[i][0] / h)), int(std::floor(x[i][1] / h)), int(std::floor(x[i][2] / h))};
        auto& c = cells[key];
        c.first += double(L[i]) / double(cap[i]);
        c.second += 1;
    }
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const auto& [k, c] : cells) {
        if (c.second < 5) continue;
        const double m = c.first / c.second;
        sum += m;
        sum2 += m * m;
        ++n;
    }
    if (n < 2 || sum <= 0) return 0;
    const double mean = sum / n, var = std::max(0.0, sum2 / n - mean * mean);
    return std::sqrt(var) / mean;
}
/// Lacey index of the liquid in the mix over cells of side h: component A is the liquid volume,
/// the total is liquid + solid (core) volume of each particle, water particles included.
template <class Scene>
double liquid_lacey(const Scene& s, double h) {
    const auto& p = s.particles();
    std::vector<double> a(p.size()), t(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double c = p.template column<field::core_radius>()[i];
        a[i] = p.template column<field::liquid_volume>()[i];
        t[i] = a[i] + 4.0 / 3.0 * M_PI * c * c * c;
    }
    const auto& x = p.template column<field::position>();
    return analysis::lacey_index(std::span(x.data(), p.size()), std::span<const double>(a), std::span<const double>(t), {h});
}
}  // namespace

int main(int argc, char** argv) {
    examples::cli args(argc, argv, help,
                       {"out", "meshes", "radius", "fill", "water", "t-mix", "frames", "threads", "checkpoint",
                        "checkpoint-every", "stop-at", "resume"},
                       {"full"});
    try {
        const bool full = args.has("full");
        const double r = args.number("radius", full ? 1.5e-3 : 3e-3);
        const double fill = args.number("fill", 0.03);
        const double t_mix = args.number("t-mix", full ? 60.0 : 1.5);
        const std::filesystem::path out = args.text("out", "mortar-output");
        const std::filesystem::path meshes = args.text("meshes", WETDEM_SOURCE_DIR "/examples/meshes");
        if (args.has("threads")) set_threads(int(args.integer("threads", 1)));
        const auto checkpoint = args.text("checkpoint"), resume = args.text("resume");
        const double checkpoint_every = args.number("checkpoint-every", 0.0);
        const auto stop_at = args.number("stop-at");
        if (!(checkpoint_every >= 0)) throw invalid_parameter("--checkpoint-every", checkpoint_every, "[0, inf) s");
        if (checkpoint_every > 0 && !checkpoint) throw state_error("--checkpoint-every needs --checkpoint FILE");
        if (stop_at && !checkpoint) throw state_error("--stop-at needs --checkpoint FILE (where to write the state)");
        std::filesystem::create_directories(out);

        // the scene (mortar_mixer.hpp): bowl and beater, liquids, cement bed, water
        examples::mortar::options o;
        o.r = r;
        o.fill = fill;
        o.water = args.number("water", o.water);
        o.meshes = meshes;
        auto mix = std::make_unique<examples::mortar::mixer>();
        examples::mortar::build(*mix, o);
        auto& s = mix->s;
        const auto bowl = mix->bowl, beater = mix->beater;
        const std::size_t ncement = mix->cement_count;
        const double t_settle = o.t_settle;
        const double dt = s.time_step();
        io::pvd_series series(out, "mortar");
        const auto csv_path = out / "mixing.csv";
        std::ofstream csv;
        auto dry_fraction = [&](double zlo, double zhi) {
            const auto& p = s.particles();
            std::size_t dry = 0, all = 0;
            for (std::size_t i = 0; i < p.size(); ++i) {
                if (!(p.column<field::core_radius>()[i] > 0)) continue;
                const double z = p.column<field::position>()[i][2];
                if (z < zlo || z >= zhi) continue;
                ++all;
                // practically dry: below a tenth of its capacity (the white of Figure 11)
                if (double(p.column<field::liquid_volume>()[i]) < 0.1 * double(p.column<field::capacity>()[i])) ++dry;
            }
            return all ? double(dry) / double(all) : 0.0;
        };
        auto droplets = [&] {
            std::size_t d = 0;
            for (auto c : s.particles().column<field::core_radius>()) d += !(c > 0);
            return d;
        };

        // the run's own numbers that a checkpoint carries besides the scene: the options that
        // define the scene, the power sum, the next frame, the frames written and the CSV's length
        const double water_fraction = args.number("water", 0.6);
        double power_sum = 0;
        long power_n = 0;
        double next_frame = 0, sim_mix_start = 0;
        auto write_checkpoint = [&] {
            csv.flush();
            io::checkpoint_writer w;
            w(r, fill, water_fraction, power_sum, power_n, next_frame, sim_mix_start, series.times(),
              std::uint64_t(std::filesystem::file_size(csv_path)));
            io::save_checkpoint(s, *checkpoint, w.bytes());
        };

        const auto t0 = std::chrono::steady_clock::now();
        if (resume) {
            const std::string user = io::load_checkpoint(s, *resume);
            io::checkpoint_reader rd(user, *resume);
            double r0 = 0, fill0 = 0, water0 = 0;
            std::vector<double> frame_times;
            std::uint64_t csv_bytes = 0;
            rd(r0, fill0, water0, power_sum, power_n, next_frame, sim_mix_start, frame_times, csv_bytes);
            rd.expect_end();
            examples::check_saved_options({"--radius", "--fill", "--water"}, {r, fill, water_fraction}, {r0, fill0, water0},
                                          *resume);
            series.continue_from(frame_times);
            examples::reopen_csv_at(csv, csv_path, csv_bytes);
        } else {
            csv.open(csv_path, std::ios::trunc);
            if (!csv) throw file_error(csv_path.string(), "cannot open for writing");
            csv << "t,dry_fraction,saturation_cov,lacey_liquid,beater_power_W,beater_torque_z_Nm,bowl_torque_z_Nm,droplets\n";
            // settle, then start the beater
            s.run(std::size_t(t_settle / dt));
            examples::mortar::start_beater(*mix);
            next_frame = sim_mix_start = s.time();
        }
        const double t_end = t_settle + t_mix;
        const long frames = args.integer("frames", 20);
        const double frame_dt = t_mix / double(std::max(1L, frames));
        // the next periodic checkpoint: on the grid sim_mix_start + k S
        auto next_checkpoint = [&] {
            return sim_mix_start + checkpoint_every * (std::floor((s.time() - sim_mix_start) / checkpoint_every + 1e-9) + 1);
        };
        double checkpoint_due = checkpoint_every > 0 ? next_checkpoint() : std::numeric_limits<double>::infinity();
        const auto t_mix_start = std::chrono::steady_clock::now();
        const double sim_resume = s.time();
        while (s.time() < t_end - 0.5 * dt) {
            const auto chunk = std::size_t(std::max(1.0, std::round(std::min(0.01, t_end - s.time()) / dt)));
            s.run(chunk);
            const double pw = s.wall_power(beater).value();
            power_sum += pw;
            ++power_n;
            csv << s.time() << "," << dry_fraction(-1, 1) << "," << saturation_cov(s, 0.02) << "," << liquid_lacey(s, 0.02)
                << "," << pw << ","
                << s.wall_torque(beater).si()[2] << "," << s.wall_torque(bowl).si()[2] << "," << droplets() << "\n";
            if (s.time() >= next_frame) {
                series.write(s.particles(), s.time());
                next_frame += frame_dt;
                // time left from the pace of the mixing so far (the settling ran faster)
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_mix_start).count();
                const double pace = el / std::max(1e-12, s.time() - sim_resume);
                std::cerr << "mortar_mixer: t = " << s.time() << " s of " << t_end << " s, " << s.size()
                          << " particles, about " << int(pace * (t_end - s.time())) << " s left\n";
            }
            if (stop_at && s.time() >= *stop_at - 0.5 * dt) {
                write_checkpoint();
                examples::json_object j;
                j.add("stopped_at", s.time()).add("steps", s.steps()).add("checkpoint", *checkpoint);
                std::cout << j.str() << std::endl;
                return 0;
            }
            if (s.time() >= checkpoint_due - 0.5 * dt) {
                write_checkpoint();
                checkpoint_due = next_checkpoint();
            }
        }
        series.write(s.particles(), s.time());
        if (checkpoint) write_checkpoint();
        // the end state: histogram of saturation, a slice for the moisture map
        std::ofstream hist(out / "histogram.csv"), slice(out / "slice.csv");
        hist << "saturation_bin_low,saturation_bin_high,particles\n";
        slice << "x,z,saturation\n";
        std::vector<std::size_t> bins(12, 0);
        const auto& p = s.particles();
        double zmin = 1e9, zmax = -1e9;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!(p.column<field::core_radius>()[i] > 0)) continue;
            const double sat = double(p.column<field::liquid_volume>()[i]) / double(p.column<field::capacity>()[i]);
            bins[std::min<std::size_t>(11, std::size_t(sat * 10))] += 1;
            const auto& x = p.column<field::position>()[i];
            zmin = std::min(zmin, double(x[2]));
            zmax = std::max(zmax, double(x[2]));
            if (std::abs(double(x[1])) < 2 * r) slice << x[0] << "," << x[2] << "," << sat << "\n";
        }
        for (std::size_t b = 0; b < bins.size(); ++b) hist << 0.1 * double(b) << "," << 0.1 * double(b + 1) << "," << bins[b] << "\n";
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        examples::json_object j;
        j.add("particles", ncement)
            .add("steps", s.steps())
            .add("dt", dt)
            .add("dry_fraction", dry_fraction(-1, 1))
            .add("dry_fraction_bottom", dry_fraction(-1, zmin + 0.015))
            .add("dry_fraction_top", dry_fraction(zmin + 0.015, 1))
            .add("saturation_cov", saturation_cov(s, 0.02))
            .add("lacey_liquid", liquid_lacey(s, 0.02))
            .add("mean_power", power_n ? power_sum / double(power_n) : 0.0)
            .add("water_added", double(s.liquid_added()[0]) * s.liquid_quantum())
            .add("water_in_scene", double(s.liquid_quanta_totals()[0]) * s.liquid_quantum())
            .add("rebuilds", s.rebuilds())
            .add("wall_seconds", wall_s);
        std::cout << j.str() << std::endl;
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
}
