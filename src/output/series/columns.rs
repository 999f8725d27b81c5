//! The columns of `series.csv` in order, each with the scenario entry it
//! is written for: the one list that the header and the check of names
//! ([`collisions`]) both read.

use super::{ENERGY_COLUMNS, ENERGY_TAIL, FLOW_COLUMNS, GLOBAL_COLUMNS, Layout, WALL_COLUMNS};

/// The scenario entry a column is written for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// A column every series has (or the audit's fixed ones).
    Fixed,
    /// `walls[k]`, `materials[k]`, `inflows[k]`.
    Wall(usize),
    /// `materials[k]`.
    Material(usize),
    /// `inflows[k]`.
    Inflow(usize),
}

/// Every column of `layout` in file order (unquoted), with its owner.
pub fn columns(layout: &Layout) -> Vec<(String, Owner)> {
    let fixed = |c: &&str| (c.to_string(), Owner::Fixed);
    let mut cols: Vec<(String, Owner)> = GLOBAL_COLUMNS.iter().map(fixed).collect();
    cols.extend(FLOW_COLUMNS.iter().map(fixed));
    for (k, name) in layout.materials.iter().enumerate() {
        cols.push((format!("mass_in_system_{name}"), Owner::Material(k)));
    }
    for (k, name) in layout.inflows.iter().enumerate() {
        cols.push((format!("inflow_backlog_{name}"), Owner::Inflow(k)));
        cols.push((format!("inflow_blocked_{name}"), Owner::Inflow(k)));
    }
    for (k, name) in layout.walls.iter().enumerate() {
        cols.extend(
            WALL_COLUMNS
                .iter()
                .map(|c| (format!("{name}_{c}"), Owner::Wall(k))),
        );
    }
    if layout.audit {
        cols.extend(ENERGY_COLUMNS.iter().map(fixed));
        for (k, n) in layout.walls.iter().enumerate() {
            cols.push((format!("work_{n}"), Owner::Wall(k)));
        }
        cols.extend(ENERGY_TAIL.iter().map(fixed));
    }
    cols
}

/// Each column name that two owners would both write: the column, the
/// owner that writes it first and the later one, once per later owner.
/// A reader of `series.csv` finds columns by name, so a shared name would
/// give it the wrong wall's values.
pub fn collisions(layout: &Layout) -> Vec<(String, Owner, Owner)> {
    let cols = columns(layout);
    let mut first: std::collections::HashMap<&str, Owner> = std::collections::HashMap::new();
    let mut out: Vec<(String, Owner, Owner)> = Vec::new();
    for (name, owner) in &cols {
        match first.get(name.as_str()) {
            Some(&earlier) if earlier != *owner => {
                if !out.iter().any(|(_, _, later)| later == owner) {
                    out.push((name.clone(), earlier, *owner));
                }
            }
            Some(_) => {}
            None => {
                first.insert(name, *owner);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::series::header;
    use crate::output::series::tests::layout;

    #[test]
    fn collisions_name_the_column_and_both_owners() {
        let header_names = |l: &Layout| {
            let h = header(l);
            h.trim_end()
                .split(',')
                .map(str::to_string)
                .collect::<Vec<_>>()
        };
        // distinct names: none, and the header has no column twice
        let ok = Layout {
            materials: vec!["coke".into()],
            inflows: vec!["feed".into()],
            ..layout(&["drum", "floor"], true)
        };
        assert!(collisions(&ok).is_empty());
        let cols = header_names(&ok);
        let unique: std::collections::HashSet<_> = cols.iter().collect();
        assert_eq!(unique.len(), cols.len());
        // floor_model_power from walls 0 and 1, reported once, on wall 1
        let c = collisions(&layout(&["floor", "floor_model"], false));
        assert_eq!(
            c,
            [(
                "floor_model_torque_axis".to_string(),
                Owner::Wall(0),
                Owner::Wall(1)
            )]
        );
        // an inflow and a wall
        let c = collisions(&Layout {
            inflows: vec!["fx".into()],
            ..layout(&["inflow_backlog"], false)
        });
        assert_eq!(
            c,
            [(
                "inflow_backlog_fx".to_string(),
                Owner::Inflow(0),
                Owner::Wall(0)
            )]
        );
        // a wall and the audit's own column, only with the audit
        assert!(collisions(&layout(&["unbalanced"], false)).is_empty());
        let c = collisions(&layout(&["unbalanced"], true));
        assert_eq!(
            c,
            [("work_unbalanced".to_string(), Owner::Wall(0), Owner::Fixed)]
        );
    }
}
