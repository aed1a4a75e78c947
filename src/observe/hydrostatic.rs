//! Hydrostatic column: particle pressure against the exact `p = ρ0 g (H - y)`.

use super::Observer;
use crate::io::plot::{write_figure, Panel, Series};
use crate::io::summary::Metric;
use crate::io::timeseries::TimeSeries;
use crate::math::Real;
use crate::particles::Kind;
use crate::scenario::build::BlockInfo;
use crate::scenario::Scene;
use crate::solver::Solver;
use std::collections::BTreeMap;
use std::path::Path;

pub struct HydrostaticPressure {
    /// Free-surface height H (m).
    top: Real,
    /// Particles above `H - 2h` are left out (the free surface's kernel deficiency).
    cutoff: Real,
    rho_g: Real,
    material: u16,
}

impl HydrostaticPressure {
    pub fn new(scene: &Scene, block: &BlockInfo) -> Self {
        let rho0 = scene.water.map(|w| w.eos.rho0).unwrap_or(1000.0);
        Self {
            top: block.max.y,
            cutoff: block.max.y - 2.0 * scene.kernel.h,
            rho_g: rho0 * scene.gravity.norm(),
            material: block.material,
        }
    }

    /// `(y, p)` of the measured particles.
    fn samples(&self, s: &Solver) -> Vec<(Real, Real)> {
        let p = &s.scene.particles;
        let mut v: Vec<(u32, Real, Real)> = (0..p.len())
            .filter(|&i| {
                p.kind[i] == Kind::Medium
                    && p.material[i] == self.material
                    && p.pos[i].y < self.cutoff
            })
            .map(|i| (p.id[i], p.pos[i].y, p.pressure[i]))
            .collect();
        v.sort_by_key(|e| e.0);
        v.into_iter().map(|(_, y, pr)| (y, pr)).collect()
    }

    /// Relative L2 error of the pressure and relative error of the fitted gradient.
    fn errors(&self, samples: &[(Real, Real)]) -> (Real, Real) {
        let (mut num, mut den) = (0.0, 0.0);
        for &(y, p) in samples {
            let exact = self.rho_g * (self.top - y);
            num += (p - exact) * (p - exact);
            den += exact * exact;
        }
        let l2 = if den > 0.0 {
            (num / den).sqrt()
        } else {
            Real::NAN
        };
        let n = samples.len() as Real;
        let my = samples.iter().map(|s| s.0).sum::<Real>() / n;
        let mp = samples.iter().map(|s| s.1).sum::<Real>() / n;
        let sxy: Real = samples.iter().map(|s| (s.0 - my) * (s.1 - mp)).sum();
        let sxx: Real = samples.iter().map(|s| (s.0 - my) * (s.0 - my)).sum();
        let slope = sxy / sxx;
        (l2, (slope + self.rho_g).abs() / self.rho_g)
    }
}

impl Observer for HydrostaticPressure {
    fn columns(&self) -> Vec<String> {
        vec!["pressure_l2_error".into(), "pressure_gradient_error".into()]
    }

    fn record(&self, s: &Solver) -> Vec<f64> {
        let (a, b) = self.errors(&self.samples(s));
        vec![a, b]
    }

    fn finish(
        &self,
        _series: &TimeSeries,
        s: &Solver,
        out: Option<&Path>,
    ) -> Result<BTreeMap<String, Metric>, String> {
        let samples = self.samples(s);
        let (l2, grad) = self.errors(&samples);
        let mut m = BTreeMap::new();
        m.insert(
            "pressure_l2_error".into(),
            Metric::new(l2, "-", "relative L2 error of particle pressure against rho g (H - y) at the end, top 2h excluded"),
        );
        m.insert(
            "pressure_gradient_error".into(),
            Metric::new(
                grad,
                "-",
                "relative error of the least-squares pressure gradient against -rho g at the end",
            ),
        );
        if let Some(dir) = out {
            let depth_max = samples.iter().map(|s| self.top - s.0).fold(0.0, Real::max);
            let panel = Panel {
                title: format!("Hydrostatic column at t = {:.2} s", s.clock.time),
                x_label: "depth H - y (m)".into(),
                y_label: "pressure (kPa)".into(),
                series: vec![
                    Series::markers(
                        "SPH particles",
                        samples
                            .iter()
                            .map(|&(y, p)| (self.top - y, p / 1e3))
                            .collect(),
                    ),
                    Series::line(
                        "exact  rho g (H - y)",
                        vec![(0.0, 0.0), (depth_max, self.rho_g * depth_max / 1e3)],
                    ),
                ],
            };
            write_figure(&dir.join("pressure_profile"), &[panel])?;
        }
        Ok(m)
    }
}
