//! The step's flow stage ([`crate::flow`]) and the mass it accounts for.

use super::Simulation;
use crate::flow::Exchanged;

impl Simulation {
    /// The flow stage ([`crate::flow::Flow::exchange`]) if an inflow or
    /// outflow is due; `moved2` is the largest squared displacement (m^2)
    /// since the lists' particles were listed.
    pub(super) fn exchange(&mut self, moved2: f64) -> Exchanged {
        let t = self.time();
        if self.state.flow.is_empty() || !self.state.flow.due(self.state.step, t) {
            return Exchanged::default();
        }
        let at = (self.state.step, t, (self.params.dt, self.params.gravity));
        let lists = (&self.state.nl, moved2.sqrt());
        let changed =
            (self.state.flow).exchange(&mut self.state.particles, &self.state.walls, at, lists);
        if let Some(a) = &mut self.last.energy {
            a.flow = self.state.flow.ledger.energy;
        }
        changed
    }

    /// Mass of the particles in the run (kg), in storage order, and per
    /// material.
    pub fn mass_in_system(&self) -> (f64, Vec<f64>) {
        let p = &self.state.particles;
        let named = self.state.flow.ledger.material_inserted.len();
        let kinds = (p.material.iter().map(|&m| m as usize + 1)).fold(named.max(1), usize::max);
        let mut by = vec![0.0; kinds];
        for (m, &k) in p.mass.iter().zip(&p.material) {
            by[k as usize] += m;
        }
        (p.mass.iter().fold(0.0, |a, m| a + m), by)
    }
}
