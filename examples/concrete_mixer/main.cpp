// concrete_mixer: gravel, cement and water in a pan mixer (paper section 5, Figure 12).
//
// A pan with a central column (examples/meshes/pan_mixer_pan.stl) holds a dry premix of gravel and
// simulated cement particles (each stands for cement grains of 10 micrometres); a three-arm mixing
// star (pan_mixer_blades.stl) turns about the pan axis. After a dry phase water is added as
// particles over the pan. What the paper reports, and what this example shows:
//   1. liquid bridges between moist particles add cohesion: the power draw of the star rises;
//   2. cement particles that reach their capacity turn suspension (paste): no bridges, the low
//      friction of the paste material and the Bingham law (eq. 4) between them: the power drops.
// The relative power is the star's power over its mean in the dry phase.
//
// Outputs in --out DIR: power.csv (time, power, relative power, moist / suspension fractions,
// bridges, suspension contacts, Lacey index of gravel vs cement, water particles present),
// concrete.pvd (VTU series), a JSON summary on stdout; scripts/plot_concrete.py draws
// relative_power.png from power.csv.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <wetdem/analysis/mixing.hpp>
#include <wetdem/io/checkpoint.hpp>
#include <wetdem/wetdem.hpp>

#include "../common/cli.hpp"
#include "../common/phases.hpp"
#include "../common/resume.hpp"
#include "concrete_mixer.hpp"

namespace {
const char* help = R"(usage: concrete_mixer [options]

  --out DIR          output folder (default concrete-output)
  --meshes DIR       folder of pan_mixer_pan.stl and pan_mixer_blades.stl (default: the source tree's)
  --scale S          size of the mixer against the meshes (default 0.5: a 0.375 m laboratory pan)
  --gravel-radius R  gravel particle radius (m, default 6e-3)
  --cement-radius R  simulated cement particle radius (m, default 4e-3)
  --fill H           height of the dry premix bed (m, default 0.04)
  --rpm N            mixing star speed (rev/min, default 30)
  --water F          water added, as a fraction of the mix's total capacity (default 1.15)
  --t-dry T          dry mixing before the water (s, default 1.5)
  --t-water T        duration of the water addition (s, default 0.5)
  --t-wet T          mixing after the water starts (s, default 4.0)
  --droplet-radius R water droplet radius (m, default: the gravel radius)
  --permeability K   permeability of the cement particles' pores (m^2, default 1e-8; see the source)
  --exchange X       shear-exchange fraction x of eq. (2) per second (default 20; see the source)
  --suspension-saturation S  liquid / capacity at which a cement particle turns paste (default 0.95)
  --bond-scale B     surface tension factor of the liquids (default 10; see the source)
  --skin S           Verlet skin (m, default: the cement radius)
  --full             the full-size pan (scale 1), 60 s of wet mixing
  --checkpoint FILE  write a checkpoint of the run to FILE at the end (io/checkpoint.hpp)
  --stop-at T        stop once the simulated time reaches T s (needs --checkpoint): writes the
                     checkpoint and prints {"stopped_at", "steps", "checkpoint"}
  --resume FILE      continue the run a checkpoint holds, to the end (same options and --out;
                     another geometry, radius, fill, speed or water is an error naming it)
  --frames N         VTU frames (default 20)
  --threads T        threads (default: all)

Prints progress with the time left on stderr and a JSON summary on stdout: particles, steps, dt,
dry_power (W, mean of the dry phase's second half), peak_relative_power, peak_time (s after the
water started), final_relative_power (mean of the last 10 % of the run), moist_fraction_peak,
suspension_fraction_end, water_added, water_in_scene (m^3), escaped (particles out of the pan: 0), wall_seconds.
)";
using namespace wetdem;
namespace u = wetdem::units;

/// Lacey index of gravel in the solid mix over cells of side h (0 segregated, 1 random).
template <class Scene>
double gravel_lacey(const Scene& s, double h, std::uint16_t gravel) {
    const auto& p = s.particles();
    std::vector<double> a(p.size()), t(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double c = p.template column<field::core_radius>()[i];
        t[i] = 4.0 / 3.0 * M_PI * c * c * c;
        a[i] = p.template column<field::material>()[i] == gravel ? t[i] : 0.0;
    }
    const auto& x = p.template column<field::position>();
    return analysis::lacey_index(std::span(x.data(), p.size()), std::span<const double>(a), std::span<const double>(t), {h});
}

}  // namespace

int main(int argc, char** argv) {
    examples::cli args(argc, argv, help,
                       {"out", "meshes", "scale", "gravel-radius", "cement-radius", "fill", "rpm", "water", "t-dry",
                        "t-water", "t-wet", "frames", "threads", "droplet-radius", "bond-scale", "skin", "checkpoint",
                        "stop-at", "resume", "permeability", "exchange", "suspension-saturation"},
                       {"full"});
    try {
        const bool full = args.has("full");
        const double scale = args.number("scale", full ? 1.0 : 0.5);
        const double rg = args.number("gravel-radius", 6e-3), rc = args.number("cement-radius", 4e-3);
        const double fill = args.number("fill", full ? 0.08 : 0.04);
        const double rpm = args.number("rpm", 30.0);
        const double t_dry = args.number("t-dry", 1.5), t_water = args.number("t-water", 0.5);
        const double t_wet = args.number("t-wet", full ? 60.0 : 4.0);
        const std::filesystem::path out = args.text("out", "concrete-output");
        const std::filesystem::path meshes = args.text("meshes", WETDEM_SOURCE_DIR "/examples/meshes");
        if (args.has("threads")) set_threads(int(args.integer("threads", 1)));
        std::filesystem::create_directories(out);

        // the scene (concrete_mixer.hpp): materials, pan and star, liquids, premix, water
        examples::concrete::options o;
        o.scale = scale;
        o.gravel_radius = rg;
        o.cement_radius = rc;
        o.fill = fill;
        o.rpm = rpm;
        o.water = args.number("water", o.water);
        o.t_dry = t_dry;
        o.t_water = t_water;
        o.permeability = args.number("permeability", o.permeability);
        o.exchange = args.number("exchange", o.exchange);
        o.suspension_saturation = args.number("suspension-saturation", o.suspension_saturation);
        o.bond_scale = args.number("bond-scale", o.bond_scale);
        o.droplet_radius = args.number("droplet-radius", rg);
        o.skin = args.number("skin", rc);
        o.meshes = meshes;
        auto mix = std::make_unique<examples::concrete::mixer>();
        examples::concrete::build(*mix, o);
        auto& s = mix->s;
        const auto gravel = mix->gravel;
        const auto pan = mix->pan, star = mix->star;
        const std::size_t ng = mix->gravel_count, nc = mix->cement_count;
        const double t_settle = o.t_settle;
        const double dt = s.time_step();
        std::cerr << "concrete_mixer: " << ng << " gravel + " << nc << " cement particles, dt = " << dt << " s\n";

        const auto t0 = std::chrono::steady_clock::now();
        const double t_water0 = t_settle + t_dry, t_end = t_water0 + t_wet;
        io::pvd_series series(out, "concrete");
        const auto csv_path = out / "power.csv";
        std::ofstream csv;
        const long frames = args.integer("frames", 20);
        const double frame_dt = (t_end - t_settle) / double(std::max(1L, frames));
        // the run's own numbers a checkpoint carries besides the scene (as in mortar_mixer)
        double t_start = 0, next_frame = 0, dry_sum = 0, moist_peak = 0;
        long dry_n = 0;
        std::vector<double> power_t, power_w;  // (t after water, W) per sample
        const std::vector<double> options{scale, rg, rc, fill, rpm, o.water, t_dry, t_water, o.permeability,
                                          o.exchange, o.suspension_saturation, o.bond_scale, o.droplet_radius};
        const auto checkpoint = args.text("checkpoint"), resume = args.text("resume");
        const auto stop_at = args.number("stop-at");
        if (stop_at && !checkpoint) throw state_error("--stop-at needs --checkpoint FILE (where to write the state)");
        auto write_checkpoint = [&] {
            csv.flush();
            io::checkpoint_writer w;
            w(options, t_start, next_frame, dry_sum, dry_n, moist_peak, power_t, power_w, series.times(),
              std::uint64_t(std::filesystem::file_size(csv_path)));
            io::save_checkpoint(s, *checkpoint, w.bytes());
        };
        if (resume) {
            const std::string user = io::load_checkpoint(s, *resume);
            io::checkpoint_reader rd(user, *resume);
            std::vector<double> saved, frame_times;
            std::uint64_t csv_bytes = 0;
            rd(saved, t_start, next_frame, dry_sum, dry_n, moist_peak, power_t, power_w, frame_times, csv_bytes);
            rd.expect_end();
            examples::check_saved_options({"--scale", "--gravel-radius", "--cement-radius", "--fill", "--rpm", "--water",
                                           "--t-dry", "--t-water", "--permeability", "--exchange",
                                           "--suspension-saturation", "--bond-scale", "--droplet-radius"},
                                          options, saved, *resume);
            series.continue_from(frame_times);
            examples::reopen_csv_at(csv, csv_path, csv_bytes);
        } else {
            csv.open(csv_path, std::ios::trunc);
            csv << "t,t_after_water,power_W,relative_power,torque_z_Nm,pan_torque_z_Nm,moist_fraction,suspension_fraction,"
                   "bridges,suspension_contacts,lacey_gravel,droplets\n";
            // settle briefly, then start the star and mix dry
            s.run(std::size_t(t_settle / dt));
            examples::concrete::start_star(*mix, o);
            next_frame = t_start = s.time();
        }
        if (!csv) throw file_error(csv_path.string(), "cannot open for writing");
        auto fractions = [&] {
            std::size_t moist = 0, susp = 0, solid = 0, drops = 0;
            const auto& p = s.particles();
            for (std::size_t i = 0; i < p.size(); ++i) {
                const auto st = s.moisture_state(i);
                if (st == liquid::state::liquid) {
                    ++drops;
                    continue;
                }
                ++solid;
                moist += st == liquid::state::moist;
                susp += st == liquid::state::suspension;
            }
            return std::tuple{solid ? double(moist) / double(solid) : 0.0, solid ? double(susp) / double(solid) : 0.0, drops};
        };
        const auto wall0 = std::chrono::steady_clock::now();
        const double sim_resume = s.time();
        const double sample = 0.01;
        while (s.time() < t_end - 0.5 * dt) {
            // power averaged over each sample interval (the star's power fluctuates step to step)
            const auto chunk = std::size_t(std::max(1.0, std::round(std::min(sample, t_end - s.time()) / dt)));
            double pw = 0, tq = 0, tq_pan = 0;
            for (std::size_t k = 0; k < chunk; ++k) {
                s.run(1);
                pw += s.wall_power(star).value();
                tq += s.wall_torque(star).si()[2];
                tq_pan += s.wall_torque(pan).si()[2];
            }
            pw /= double(chunk);
            tq /= double(chunk);
            tq_pan /= double(chunk);
            const double ta = s.time() - t_water0;
            if (ta < 0 && s.time() > t_start + 0.5 * t_dry) {
                dry_sum += pw;
                ++dry_n;
            }
            const double rel = dry_n ? pw / (dry_sum / double(dry_n)) : 0.0;
            const auto [moist, susp, drops] = fractions();
            moist_peak = std::max(moist_peak, moist);
            power_t.push_back(ta);
            power_w.push_back(pw);
            csv << s.time() << "," << ta << "," << pw << "," << rel << "," << tq << "," << tq_pan << "," << moist << ","
                << susp << "," << s.bridge_count() << "," << s.suspension_contact_count() << ","
                << gravel_lacey(s, 4 * rg, gravel.value) << "," << drops << "\n";
            if (s.time() >= next_frame) {
                series.write(s.particles(), s.time());
                next_frame += frame_dt;
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
                const double pace = el / std::max(1e-12, s.time() - sim_resume);
                std::cerr << "concrete_mixer: t = " << s.time() << " s of " << t_end << " s, " << s.size()
                          << " particles, relative power " << rel << ", about " << int(pace * (t_end - s.time()))
                          << " s left\n";
            }
            if (stop_at && s.time() >= *stop_at - 0.5 * dt) {
                write_checkpoint();
                examples::json_object j;
                j.add("stopped_at", s.time()).add("steps", s.steps()).add("checkpoint", *checkpoint);
                std::cout << j.str() << std::endl;
                return 0;
            }
        }
        series.write(s.particles(), s.time());
        if (checkpoint) write_checkpoint();

        // the curve of Figure 12: relative power smoothed over 0.3 s windows after the water
        const double dry_power = dry_n ? dry_sum / double(dry_n) : 0.0;
        const double window = 0.3;
        double peak = 0, peak_t = 0;
        for (std::size_t k = 0; k < power_t.size(); ++k) {
            if (power_t[k] < 0) continue;
            double sum = 0;
            int n = 0;
            for (std::size_t m = k; m < power_t.size() && power_t[m] < power_t[k] + window; ++m, ++n) sum += power_w[m];
            if (power_t[k] + window > t_wet) break;
            if (n && sum / n > peak) {
                peak = sum / n;
                peak_t = power_t[k] + 0.5 * window;
            }
        }
        double tail = 0;
        int tail_n = 0;
        for (std::size_t k = 0; k < power_t.size(); ++k)
            if (power_t[k] > 0.9 * t_wet) {
                tail += power_w[k];
                ++tail_n;
            }
        const auto [moist_end, susp_end, drops_end] = fractions();
        // particles out of the pan (below its bottom or beyond its wall): none, if the mixer holds
        auto escaped = [&] {
            const double R = 0.375 * scale;
            std::size_t n = 0;
            for (const auto& x : s.particles().column<field::position>())
                n += x[2] < -0.01 || std::hypot(double(x[0]), double(x[1])) > R + 0.01;
            return n;
        };
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        examples::json_object j;
        j.add("particles", ng + nc)
            .add("gravel", ng)
            .add("cement", nc)
            .add("steps", s.steps())
            .add("dt", dt)
            .add("dry_power", dry_power)
            .add("peak_relative_power", dry_power > 0 ? peak / dry_power : 0.0)
            .add("peak_time", peak_t)
            .add("final_relative_power", dry_power > 0 && tail_n ? tail / tail_n / dry_power : 0.0)
            .add("moist_fraction_peak", moist_peak)
            .add("moist_fraction_end", moist_end)
            .add("suspension_fraction_end", susp_end)
            .add("droplets_end", drops_end)
            .add("escaped", escaped())
            .add("lacey_gravel", gravel_lacey(s, 4 * rg, gravel.value))
            .add("water_added", double(s.liquid_added()[0]) * s.liquid_quantum())
            .add("water_in_scene", double(s.liquid_quanta_totals()[0]) * s.liquid_quantum())
            .add("rebuilds", s.rebuilds())
            .add("rebuilds_by_motion", s.rebuild_causes().particles)
            .add("rebuilds_by_droplets", s.rebuild_causes().liquid_particles)
            .add("list_entries_per_particle", double(s.pairs().size()) / double(std::max<std::size_t>(1, s.size())))
            .add("wall_seconds", wall_s)
            .add_raw("time_shares", examples::time_shares(s.phase_seconds(), s.phase_seconds().total()));
        std::cout << j.str() << std::endl;
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
}
