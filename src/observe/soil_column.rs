//! Soil column at rest: vertical stress against `-ρ g (H - y)`, horizontal stress against
//! `K0` times it (`K0 = 1 - sin φ`, Jaky), measured away from the free surface and the floor
//! (2h from each), and the settlement of the top layer.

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

pub struct SoilColumn {
    top: Real,
    bottom: Real,
    band: Real,
    rho_g: Real,
    k0: Real,
    material: u16,
    /// `(id, initial y)` of the top layer, for the settlement.
    top_layer: Vec<(u32, Real)>,
}

impl SoilColumn {
    pub fn new(scene: &Scene, block: &BlockInfo) -> Self {
        let soil = scene.soil.expect("validated: a soil scene");
        let p = &scene.particles;
        let top_layer = (0..p.len())
            .filter(|&i| {
                p.kind[i] == Kind::Medium
                    && p.material[i] == block.material
                    && p.pos[i].y > block.max.y - scene.dx
            })
            .map(|i| (p.id[i], p.pos[i].y))
            .collect();
        Self {
            top: block.max.y,
            bottom: block.min.y,
            band: 2.0 * scene.kernel.h,
            rho_g: soil.rho0 * scene.gravity.norm(),
            k0: 1.0 - soil.phi.sin(),
            material: block.material,
            top_layer,
        }
    }

    /// `(y, σ_yy, σ_xx)` of the measured particles, by id.
    fn samples(&self, s: &Solver) -> Vec<(Real, Real, Real)> {
        let p = &s.scene.particles;
        let mut v: Vec<(u32, Real, Real, Real)> = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Medium && p.material[i] == self.material)
            .filter(|&i| p.pos[i].y > self.bottom + self.band && p.pos[i].y < self.top - self.band)
            .map(|i| {
                (
                    p.id[i],
                    p.pos[i].y,
                    p.stress[i][(1, 1)],
                    p.stress[i][(0, 0)],
                )
            })
            .collect();
        v.sort_by_key(|e| e.0);
        v.into_iter().map(|(_, y, a, b)| (y, a, b)).collect()
    }

    fn errors(&self, samples: &[(Real, Real, Real)]) -> (Real, Real) {
        let (mut ny, mut nx, mut d) = (0.0, 0.0, 0.0);
        for &(y, syy, sxx) in samples {
            let exact = -self.rho_g * (self.top - y);
            ny += (syy - exact).powi(2);
            nx += (sxx - self.k0 * exact).powi(2);
            d += exact * exact;
        }
        ((ny / d).sqrt(), (nx / (d * self.k0 * self.k0)).sqrt())
    }

    fn settlement(&self, s: &Solver) -> Real {
        let p = &s.scene.particles;
        let slot = p.slots_by_id();
        let n = self.top_layer.len().max(1) as Real;
        self.top_layer
            .iter()
            .map(|&(id, y0)| y0 - p.pos[slot[id as usize]].y)
            .sum::<Real>()
            / n
    }
}

impl Observer for SoilColumn {
    fn columns(&self) -> Vec<String> {
        vec![
            "sigma_yy_error".into(),
            "sigma_xx_error".into(),
            "settlement_m".into(),
        ]
    }

    fn record(&self, s: &Solver) -> Vec<f64> {
        let (a, b) = self.errors(&self.samples(s));
        vec![a, b, self.settlement(s)]
    }

    fn finish(
        &self,
        series: &TimeSeries,
        s: &Solver,
        out: Option<&Path>,
    ) -> Result<BTreeMap<String, Metric>, String> {
        let samples = self.samples(s);
        let (ey, ex) = self.errors(&samples);
        let settle = series.column("settlement_m").unwrap_or_default();
        let half = settle.len() / 2;
        let drift =
            settle.last().copied().unwrap_or(0.0) - settle.get(half).copied().unwrap_or(0.0);
        let mut m = BTreeMap::new();
        m.insert("sigma_yy_error".into(), Metric::new(ey, "-", "relative L2 error of sigma_yy against -rho g (H - y) at the end, 2h from surface and floor excluded"));
        m.insert(
            "sigma_xx_error".into(),
            Metric::new(
                ex,
                "-",
                "relative L2 error of sigma_xx against K0 sigma_yy(exact), K0 = 1 - sin(phi)",
            ),
        );
        m.insert(
            "settlement".into(),
            Metric::new(
                settle.last().copied().unwrap_or(0.0),
                "m",
                "drop of the top layer's mean height over the run",
            ),
        );
        m.insert(
            "settlement_second_half".into(),
            Metric::new(
                drift,
                "m",
                "drop of the top layer over the second half of the run (drift of the free surface)",
            ),
        );
        if let Some(dir) = out {
            let depth = self.top - self.bottom;
            let panel = Panel {
                title: format!("Soil column at t = {:.2} s", s.clock.time),
                x_label: "depth H - y (m)".into(),
                y_label: "stress (kPa, compression negative)".into(),
                series: vec![
                    Series::markers(
                        "sigma_yy SPH",
                        samples
                            .iter()
                            .map(|&(y, a, _)| (self.top - y, a / 1e3))
                            .collect(),
                    ),
                    Series::markers(
                        "sigma_xx SPH",
                        samples
                            .iter()
                            .map(|&(y, _, b)| (self.top - y, b / 1e3))
                            .collect(),
                    ),
                    Series::line(
                        "-rho g (H - y)",
                        vec![(0.0, 0.0), (depth, -self.rho_g * depth / 1e3)],
                    ),
                    Series::line(
                        "K0 (-rho g (H - y))",
                        vec![(0.0, 0.0), (depth, -self.k0 * self.rho_g * depth / 1e3)],
                    ),
                ],
            };
            write_figure(&dir.join("stress_profile"), &[panel])?;
        }
        Ok(m)
    }
}
