//! The chute's torque about the furnace axis and its drive power, from
//! `series.csv`.
//!
//! The chute turns about the furnace axis through its pivot, so the
//! chute wall's torque point is on the axis and its `NAME_tz` column
//! (docs/output.md) is the torque the particles exert on the chute about
//! the axis, `T_z` (N m). With the chute spinning at
//! `omega = 2 pi rpm / 60` (rad/s) about +z, the drive supplies the
//! negative of that torque, so the power the spin drive feeds into the
//! bed is `P_spin = -T_z omega` (W; positive: energy into the bed), the
//! sign of `NAME_power`. `NAME_power` itself is the whole drive's power
//! (spin and tilt, `-(F . v_o + T . W_w)`), reported beside it.

use crate::analysis::series::Table;
use serde::{Deserialize, Serialize};

/// The chute's means over a time window.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChuteMeans {
    /// `series.csv` rows in the window.
    pub rows: usize,
    /// Mean torque of the particles on the chute about the furnace axis,
    /// `T_z` (N m); `null` without rows or without the column.
    pub torque_axis_nm: Option<f64>,
    /// Mean power of the spin drive, `-T_z omega` (W).
    pub spin_power_w: Option<f64>,
    /// Mean of the chute's `NAME_power` column, spin and tilt (W).
    pub drive_power_w: Option<f64>,
}

/// The means over the rows with `t0 <= time <= t1` (s) of wall `wall`
/// spinning at `rpm` (rev/min) about +z.
pub fn means(series: &Table, wall: &str, rpm: f64, t0: f64, t1: f64) -> ChuteMeans {
    let Some(time) = series.column("time") else {
        return ChuteMeans::default();
    };
    let rows: Vec<usize> = (0..time.len())
        .filter(|&k| time[k] >= t0 && time[k] <= t1)
        .collect();
    let mean = |name: &str| {
        let c = series.column(name)?;
        (!rows.is_empty()).then(|| rows.iter().map(|&k| c[k]).sum::<f64>() / rows.len() as f64)
    };
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let torque = mean(&format!("{wall}_tz"));
    ChuteMeans {
        rows: rows.len(),
        torque_axis_nm: torque,
        spin_power_w: torque.map(|t| -t * omega),
        drive_power_w: mean(&format!("{wall}_power")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_over_the_window_with_the_drive_sign() {
        let t =
            Table::parse("time,chute_tz,chute_power\n0,9,0\n1,-2,1\n2,-4,3\n3,100,100\n").unwrap();
        let m = means(&t, "chute", 60.0, 0.5, 2.5);
        assert_eq!(m.rows, 2);
        assert_eq!(m.torque_axis_nm, Some(-3.0));
        // 60 rpm = 2 pi rad/s; the particles hold the chute back (T_z < 0)
        // so the drive feeds 3 * 2 pi W into the bed
        assert!((m.spin_power_w.unwrap() - 6.0 * std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(m.drive_power_w, Some(2.0));
        let none = means(&t, "other", 60.0, 0.5, 2.5);
        assert_eq!((none.torque_axis_nm, none.drive_power_w), (None, None));
    }
}
