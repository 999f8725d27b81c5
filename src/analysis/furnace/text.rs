//! The furnace metrics as readable tables (`scree analyze` without `--json`).

use super::FurnaceMetrics;
use std::fmt::Write;

/// A number with `p` decimals, or `-` for a missing one.
fn cell(x: Option<f64>, p: usize) -> String {
    x.filter(|x| x.is_finite())
        .map_or_else(|| "-".into(), |x| format!("{x:.p$}"))
}

/// The metrics as tables: per batch its radial table, rings, sectors and
/// chute; then the ore/coke ratio.
pub fn table(m: &FurnaceMetrics) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "case  furnace\nstock level {:.4} m, throat radius {:.4} m, radial bins {:.4} m wide, {} sectors\n\
         initial bed {} particles, unassigned {}",
        m.stock_level_m,
        m.throat_radius_m,
        m.bin_width_m,
        m.sectors,
        m.initial_bed_particles,
        m.unassigned_particles
    );
    for b in &m.batches {
        let _ = writeln!(
            s,
            "\nbatch `{}` ({}, {}): feed {:.3}-{:.3} s, end frame at {} s; {} particles charged, \
             {} in the burden ({:.4} kg)",
            b.name,
            b.material,
            b.kind,
            b.feed_start_s,
            b.feed_end_s,
            cell(b.end_time_s, 3),
            b.particles_charged,
            b.particles_burden,
            b.burden_mass_kg
        );
        let _ = writeln!(
            s,
            "  {:>9} {:>9} {:>11} {:>10} {:>10} {:>8}",
            "r (m)", "h (m)", "layer (m)", "mass (kg)", "d (mm)", "S"
        );
        for (i, r) in m.bin_radius_m.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:>9.4} {:>9} {:>11} {:>10.4} {:>10} {:>8}",
                r,
                cell(b.profile.height_m.get(i).copied().flatten(), 4),
                cell(b.layer_thickness_m.get(i).copied().flatten(), 4),
                b.mass_by_radius_kg.get(i).copied().unwrap_or(0.0),
                cell(
                    b.mean_diameter_m.get(i).copied().flatten().map(|d| d * 1e3),
                    3
                ),
                cell(b.segregation_index.get(i).copied().flatten(), 3),
            );
        }
        let _ = writeln!(
            s,
            "  {:>10} {:>16} {:>14} {:>10} {:>10}",
            "tilt (deg)", "window (s)", "landing r (m)", "sd (m)", "particles"
        );
        for r in &b.rings {
            let _ = writeln!(
                s,
                "  {:>10.2} {:>16} {:>14} {:>10} {:>10}",
                r.tilt_deg,
                format!("{:.3}-{:.3}", r.start_s, r.end_s),
                cell(r.landing_radius_mean_m, 4),
                cell(r.landing_radius_std_m, 4),
                r.particles
            );
        }
        let masses: Vec<String> = b.sector_mass_kg.iter().map(|m| format!("{m:.4}")).collect();
        let _ = writeln!(
            s,
            "  sector mass (kg): {}\n  (max - min)/mean {}, CV {}",
            masses.join(" "),
            cell(b.sector_mass_range_ratio, 4),
            cell(b.sector_mass_cv, 4)
        );
        let _ = writeln!(
            s,
            "  chute: torque about the axis {} N m, spin power {} W, drive power {} W ({} rows); \
             frames every {} s",
            cell(b.chute.torque_axis_nm, 4),
            cell(b.chute.spin_power_w, 4),
            cell(b.chute.drive_power_w, 4),
            b.chute.rows,
            cell(b.frame_interval_s, 4)
        );
    }
    let oc = &m.ore_coke;
    let _ = writeln!(
        s,
        "\nore/coke (ore: {}; coke: {})\n  {:>9} {:>14} {:>18}",
        oc.ore_batches.join(", "),
        oc.coke_batches.join(", "),
        "r (m)",
        "O/C by mass",
        "O/C by thickness"
    );
    for (i, r) in m.bin_radius_m.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>9.4} {:>14} {:>18}",
            r,
            cell(oc.oc_mass_ratio.get(i).copied().flatten(), 3),
            cell(oc.oc_thickness_ratio.get(i).copied().flatten(), 3)
        );
    }
    for n in &m.notes {
        let _ = writeln!(s, "note: {n}");
    }
    s
}
