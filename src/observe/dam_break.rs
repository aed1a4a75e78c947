//! Dam break against Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, Tables 2 and 6.
//! Non-dimensional forms of the reference files: front `Z = x/a` against `T = t sqrt(2g/a)`;
//! residual height `η = h/(2a)` against `τ = t sqrt(g/a)`; `a` the column's width.
//!
//! Front: `geometry::front` (bins of width Δd from the back wall; spray beyond the first
//! sparse bin ignored).
//! Residual height: the highest particle (plus Δd/2) of the first particle layer at the back
//! wall (`x < x_back + 1.5 Δd`). At t = 0 these give `Z = 1` and `η = 1` exactly.

use super::reference::{pairs, MARTIN_MOYCE_FRONT, MARTIN_MOYCE_RESIDUAL};
use super::{geometry, interpolate, Observer};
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

pub struct DamBreak {
    back: Real,
    floor: Real,
    a: Real,
    height: Real,
    g: Real,
    dx: Real,
    /// Layers across a periodic z ([`geometry::plane_layers`]).
    layers: u32,
    material: u16,
}

/// Residual heights are compared over `τ ≤ 3` (the window; later the column is thin).
const TAU_MAX: Real = 3.0;

/// The largest clock offset fitted to the front (T units), and the grid step of the fit.
const T0_MAX: Real = 0.5;
const T0_STEP: Real = 0.001;

/// The RMS relative error of the front `Z(T - t0)` against the reference points, or NaN if the
/// run does not cover them all.
fn front_error_shifted(refs: &[(Real, Real)], t: &[Real], z: &[Real], t0: Real) -> Real {
    let mut sum = 0.0;
    for &(tr, zr) in refs {
        let ts = tr - t0;
        let v = if ts <= t.first().copied().unwrap_or(0.0) {
            z.first().copied().unwrap_or(Real::NAN)
        } else {
            match interpolate(t, z, ts) {
                Some(v) => v,
                None => return Real::NAN,
            }
        };
        sum += ((v - zr) / zr).powi(2);
    }
    (sum / refs.len() as Real).sqrt()
}

/// The offset `T0` in `[0, T0_MAX]` that minimises the front's RMS relative error, with it.
fn fit_clock_offset(refs: &[(Real, Real)], t: &[Real], z: &[Real]) -> (Real, Real) {
    let steps = (T0_MAX / T0_STEP).round() as usize;
    (0..=steps)
        .map(|k| {
            let t0 = k as Real * T0_STEP;
            (t0, front_error_shifted(refs, t, z, t0))
        })
        .filter(|p| p.1.is_finite())
        .fold((Real::NAN, Real::NAN), |best, p| {
            if best.1.is_nan() || p.1 < best.1 {
                p
            } else {
                best
            }
        })
}

impl DamBreak {
    pub fn new(scene: &Scene, block: &BlockInfo) -> Self {
        Self {
            back: block.min.x,
            floor: block.min.y,
            a: block.max.x - block.min.x,
            height: block.max.y - block.min.y,
            g: scene.gravity.norm(),
            dx: scene.dx,
            layers: geometry::plane_layers(scene, block),
            material: block.material,
        }
    }

    fn front_and_residual(&self, s: &Solver) -> (Real, Real) {
        let p = &s.scene.particles;
        let front = geometry::front(p, self.material, self.back, self.dx, self.layers);
        let residual = (0..p.len())
            .filter(|&i| {
                p.kind[i] == Kind::Medium
                    && p.material[i] == self.material
                    && p.pos[i].x - self.back < 1.5 * self.dx
            })
            .map(|i| p.pos[i].y - self.floor + 0.5 * self.dx)
            .fold(0.0, Real::max);
        (front, residual)
    }
}

impl Observer for DamBreak {
    fn columns(&self) -> Vec<String> {
        ["front_m", "residual_height_m", "T", "Z", "tau", "eta"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    fn record(&self, s: &Solver) -> Vec<f64> {
        let (front, residual) = self.front_and_residual(s);
        let t = s.clock.time;
        vec![
            front,
            residual,
            t * (2.0 * self.g / self.a).sqrt(),
            front / self.a,
            t * (self.g / self.a).sqrt(),
            residual / self.height,
        ]
    }

    fn finish(
        &self,
        series: &TimeSeries,
        _s: &Solver,
        out: Option<&Path>,
    ) -> Result<BTreeMap<String, Metric>, String> {
        let col = |n: &str| series.column(n).ok_or(format!("missing column {n}"));
        let (t_big, z, tau, eta) = (col("T")?, col("Z")?, col("tau")?, col("eta")?);
        let front_ref = pairs(MARTIN_MOYCE_FRONT);
        let resid_ref: Vec<(f64, f64)> = pairs(MARTIN_MOYCE_RESIDUAL)
            .into_iter()
            .filter(|p| p.0 <= TAU_MAX)
            .collect();
        let rms = |refs: &[(f64, f64)], xs: &[f64], ys: &[f64]| -> (Real, Real, usize) {
            let errs: Vec<(Real, Real)> = refs
                .iter()
                .filter_map(|&(x, y)| interpolate(xs, ys, x).map(|v| ((v - y) / y, v - y)))
                .collect();
            let n = errs.len();
            if n < refs.len() {
                return (Real::NAN, Real::NAN, n);
            }
            let rel = (errs.iter().map(|e| e.0 * e.0).sum::<Real>() / n as Real).sqrt();
            let abs = (errs.iter().map(|e| e.1 * e.1).sum::<Real>() / n as Real).sqrt();
            (rel, abs, n)
        };
        let (front_rel, front_abs, nf) = rms(&front_ref, &t_big, &z);
        let (res_rel, res_abs, nr) = rms(&resid_ref, &tau, &eta);
        let (t0, front_rel_offset) = fit_clock_offset(&front_ref, &t_big, &z);
        let mut m = BTreeMap::new();
        m.insert(
            "front_clock_offset_T0".into(),
            Metric::new(
                t0,
                "-",
                "clock offset T0 (T units, 0 to 0.5) fitted to the front: the experiment's gate release lags the model's start",
            ),
        );
        m.insert(
            "front_rms_rel_error_offset".into(),
            Metric::new(
                front_rel_offset,
                "-",
                "RMS of (Z_sph(T - T0) - Z_exp(T))/Z_exp(T) with the fitted clock offset T0",
            ),
        );
        let note = |n: usize, total: usize| {
            if n < total {
                format!(" (NaN: the run covers only {n} of {total} points)")
            } else {
                String::new()
            }
        };
        m.insert(
            "front_rms_rel_error".into(),
            Metric::new(
                front_rel,
                "-",
                &format!(
                    "RMS of (Z_sph - Z_exp)/Z_exp over Martin & Moyce's {} front points{}",
                    front_ref.len(),
                    note(nf, front_ref.len())
                ),
            ),
        );
        m.insert(
            "front_rms_error_Z".into(),
            Metric::new(front_abs, "-", "RMS of Z_sph - Z_exp (Z = x/a)"),
        );
        m.insert(
            "residual_rms_rel_error".into(),
            Metric::new(
                res_rel,
                "-",
                &format!(
                    "RMS of (eta_sph - eta_exp)/eta_exp over the {} points with tau <= 3{}",
                    resid_ref.len(),
                    note(nr, resid_ref.len())
                ),
            ),
        );
        m.insert(
            "residual_rms_error_eta".into(),
            Metric::new(
                res_abs,
                "-",
                "RMS of eta_sph - eta_exp (eta = h/2a), tau <= 3",
            ),
        );
        if let Some(dir) = out {
            let front = Panel {
                title: "Surge front".into(),
                x_label: "T = t sqrt(2g/a)".into(),
                y_label: "Z = x / a".into(),
                series: vec![
                    Series::line(
                        "SPH",
                        t_big
                            .iter()
                            .copied()
                            .zip(z.iter().copied())
                            .filter(|p| p.0 <= 3.6)
                            .collect(),
                    ),
                    Series::line(
                        &format!("SPH, clock shifted by T0 = {t0:.3}"),
                        t_big
                            .iter()
                            .map(|&t| t + t0)
                            .zip(z.iter().copied())
                            .filter(|p| p.0 <= 3.6)
                            .collect(),
                    ),
                    Series::markers("Martin & Moyce 1952", front_ref.clone()),
                ],
            };
            let resid = Panel {
                title: "Residual height at the back wall".into(),
                x_label: "tau = t sqrt(g/a)".into(),
                y_label: "eta = h / 2a".into(),
                series: vec![
                    Series::line(
                        "SPH",
                        tau.iter().copied().zip(eta.iter().copied()).collect(),
                    ),
                    Series::markers(
                        "Martin & Moyce 1952",
                        pairs(MARTIN_MOYCE_RESIDUAL)
                            .into_iter()
                            .filter(|p| p.0 <= tau.last().copied().unwrap_or(0.0))
                            .collect(),
                    ),
                ],
            };
            write_figure(&dir.join("dam_break"), &[front, resid])?;
        }
        Ok(m)
    }
}
