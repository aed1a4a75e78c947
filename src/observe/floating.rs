//! A body floating in a water block: where it comes to rest against Archimedes, how high it
//! first rises and how it heaves.
//!
//! Archimedes with the fall of the water level: the tank's inner area `A` (the block's x-z
//! extent) holds the water volume `V_w = Σ m/ρ` as laid; a box of horizontal area `A_b`, height
//! `h_b` and density `ρ_b` floats with the submerged volume `V_s = (ρ_b/ρ_w) A_b h_b`, the
//! level is then `H = (V_w + V_s) / A` and the draft `d = V_s / A_b`. The measured draft is
//! `H` minus the body's bottom (its centre, averaged over the last fifth of the run, minus
//! `h_b / 2`). Medium left resting on the body's top adds to its weight: the observer weighs
//! it and gives Archimedes' draft with that load too.

use super::Observer;
use crate::io::summary::Metric;
use crate::io::timeseries::TimeSeries;
use crate::math::Real;
use crate::particles::Kind;
use crate::scenario::build::{BlockInfo, Scene};
use crate::solver::Solver;
use std::collections::BTreeMap;
use std::path::Path;

pub struct Floating {
    name: String,
    /// Initial centre height, height and horizontal area of the body (m, m, m²).
    centre0_y: Real,
    height: Real,
    area: Real,
    /// Body and water density (kg/m³), the tank's area (m²) and the water's volume (m³).
    rho_body: Real,
    rho_water: Real,
    tank_area: Real,
    water_volume: Real,
}

impl Floating {
    pub fn new(scene: &Scene, block: &BlockInfo, body: &str) -> Self {
        let index = scene
            .bodies
            .bodies
            .iter()
            .position(|b| b.name == body)
            .expect("validated");
        let b = &scene.bodies.bodies[index];
        let dx = scene.dx;
        let (lo, hi) = b
            .r_ref
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), r| {
                (l.min(r.y), h.max(r.y))
            });
        let height = hi - lo + dx;
        let volume = b.ids.len() as Real * crate::scenario::build::cell_volume(dx, scene.dimension);
        let rho_water = scene.water.map(|w| w.eos.rho0).unwrap_or(1000.0);
        let p = &scene.particles;
        // The water's volume as laid, Σ m/ρ (the block's box less the sites the body took).
        let water_volume: Real = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Medium && p.material[i] == block.material)
            .map(|i| p.mass[i] / p.rho[i])
            .sum();
        Self {
            name: b.name.clone(),
            centre0_y: b.centre0.y,
            height,
            area: volume / height,
            rho_body: b.density,
            rho_water,
            // A plane scene's "area" is the tank's width times a metre of depth.
            tank_area: (block.max.x - block.min.x)
                * if scene.dimension == 2 {
                    1.0
                } else {
                    block.max.z - block.min.z
                },
            water_volume,
        }
    }
}

impl Floating {
    /// The water's surface at the end away from the body (m): see the metric's description.
    fn surface(&self, s: &Solver) -> Real {
        let p = &s.scene.particles;
        let dx = s.scene.dx;
        let b = s
            .scene
            .bodies
            .bodies
            .iter()
            .find(|b| b.name == self.name)
            .expect("built");
        // The body's width along x.
        let reach = b.r_ref.iter().map(|r| r.x.abs()).fold(0.0, Real::max) * 2.0 + dx;
        let mut top: BTreeMap<i64, Real> = BTreeMap::new();
        for i in 0..p.len() {
            if p.kind[i] == Kind::Medium && (p.pos[i].x - b.centre.x).abs() > reach {
                let col = (p.pos[i].x / dx).floor() as i64;
                let y = top.entry(col).or_insert(Real::NEG_INFINITY);
                *y = y.max(p.pos[i].y);
            }
        }
        // The median column: a particle pressed against a side wall (a column of its own,
        // just past the wall's face) or a splash does not move it.
        let mut heights: Vec<Real> = top.into_values().collect();
        heights.sort_by(Real::total_cmp);
        match heights.len() {
            0 => Real::NAN,
            n => 0.5 * (heights[(n - 1) / 2] + heights[n / 2]) + 0.5 * dx,
        }
    }

    /// Mass of the medium resting on the body at the end (kg): medium particles above the
    /// body's highest particle, inside its horizontal extent. Water carried up on the box's
    /// top does not drain off as a layer a particle or two thick.
    fn load_on_top(&self, s: &Solver) -> Real {
        let p = &s.scene.particles;
        let b = s
            .scene
            .bodies
            .bodies
            .iter()
            .find(|b| b.name == self.name)
            .expect("built");
        let half =
            |a: usize| b.r_ref.iter().map(|r| r[a].abs()).fold(0.0, Real::max) + 0.5 * s.scene.dx;
        let (hx, hz) = (half(0), half(2));
        let top = b
            .ids
            .iter()
            .map(|&id| p.pos[s.slots()[id as usize]].y)
            .fold(Real::NEG_INFINITY, Real::max);
        (0..p.len())
            .filter(|&i| {
                p.kind[i] == Kind::Medium
                    && p.pos[i].y > top
                    && (p.pos[i].x - b.centre.x).abs() < hx
                    && (p.pos[i].z - b.centre.z).abs() < hz
            })
            .map(|i| p.mass[i])
            .sum()
    }
}

impl Observer for Floating {
    fn columns(&self) -> Vec<String> {
        Vec::new()
    }

    fn record(&self, _: &Solver) -> Vec<f64> {
        Vec::new()
    }

    fn finish(
        &self,
        series: &TimeSeries,
        s: &Solver,
        _: Option<&Path>,
    ) -> Result<BTreeMap<String, Metric>, String> {
        let t = series.column("time_s").unwrap_or_default();
        let y: Vec<Real> = series
            .column(&format!("{}_dy_m", self.name))
            .unwrap_or_default()
            .iter()
            .map(|d| self.centre0_y + d)
            .collect();
        let submerged = self.rho_body / self.rho_water * self.area * self.height;
        let level = (self.water_volume + submerged) / self.tank_area;
        let draft = submerged / self.area;
        let end = t.last().copied().unwrap_or(0.0);
        let tail: Vec<Real> = t
            .iter()
            .zip(&y)
            .filter(|(&ti, _)| ti >= 0.8 * end)
            .map(|(_, &yi)| yi)
            .collect();
        let rest = tail.iter().sum::<Real>() / tail.len().max(1) as Real;
        let measured = level - (rest - 0.5 * self.height);
        // The first local maximum of the centre's height.
        let peak = (1..y.len().saturating_sub(1)).find(|&k| y[k] >= y[k - 1] && y[k] > y[k + 1]);
        let (peak_y, peak_t) = peak.map_or((Real::NAN, Real::NAN), |k| (y[k], t[k]));
        // Upward crossings of the rest height after the first peak.
        let from = peak.unwrap_or(y.len());
        let ups: Vec<Real> = (from.max(1)..y.len())
            .filter(|&k| y[k - 1] < rest && y[k] >= rest)
            .map(|k| t[k - 1] + (t[k] - t[k - 1]) * (rest - y[k - 1]) / (y[k] - y[k - 1]))
            .collect();
        let period = if ups.len() >= 2 {
            (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as Real
        } else {
            Real::NAN
        };
        let surface = self.surface(s);
        let load = self.load_on_top(s);
        // Archimedes for the body with that load: the level is the same, as the load's water
        // left the tank.
        let loaded = (submerged * self.rho_water + load) / self.rho_water / self.area;
        let key = |k: &str| format!("{}_{}", self.name, k);
        let mut m = BTreeMap::new();
        m.insert(key("draft"), Metric::new(measured, "m", "equilibrium draft: Archimedes' water level minus the body's bottom, its centre averaged over the last fifth of the run"));
        m.insert(
            key("draft_archimedes"),
            Metric::new(
                draft,
                "m",
                "Archimedes' draft (rho_body / rho_water x height)",
            ),
        );
        m.insert(
            key("draft_rel_error"),
            Metric::new(
                (measured - draft) / draft,
                "-",
                "relative error of the equilibrium draft",
            ),
        );
        m.insert(key("water_level"), Metric::new(level, "m", "Archimedes' water level with the body floating (the level falls as the body emerges)"));
        m.insert(key("medium_on_top"), Metric::new(load, "kg", "mass of the medium resting on the body at the end (above its highest particle, inside its horizontal extent)"));
        m.insert(
            key("draft_archimedes_loaded"),
            Metric::new(loaded, "m", "Archimedes' draft of the body with that load"),
        );
        m.insert(
            key("draft_rel_error_loaded"),
            Metric::new(
                (measured - loaded) / loaded,
                "-",
                "relative error of the equilibrium draft against Archimedes' draft with the load",
            ),
        );
        let from_surface = surface - (rest - 0.5 * self.height);
        m.insert(key("water_level_measured"), Metric::new(surface, "m", "water level at the end, away from the body: the median over x-columns of one spacing, farther than the body's width from its centre, of the highest medium particle, plus half a spacing"));
        m.insert(
            key("draft_from_measured_level"),
            Metric::new(
                from_surface,
                "m",
                "the measured water level minus the body's bottom at rest",
            ),
        );
        m.insert(
            key("draft_measured_rel_error"),
            Metric::new(
                (from_surface - loaded) / loaded,
                "-",
                "relative error of the draft from the measured water level against Archimedes' draft with the load",
            ),
        );
        m.insert(
            key("first_peak"),
            Metric::new(
                peak_y,
                "m",
                "height of the body's centre at its first maximum",
            ),
        );
        m.insert(
            key("first_peak_time"),
            Metric::new(peak_t, "s", "time of that maximum"),
        );
        m.insert(key("heave_period"), Metric::new(period, "s", "mean interval between upward crossings of the rest height after the first peak (NaN: fewer than two)"));
        Ok(m)
    }
}
