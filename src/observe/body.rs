//! Rigid-body measurements, recorded for every body of a scene: centre displacement from the
//! initial centre, tilt of the long axis, angular velocity, rigidity error and the net force
//! the medium and walls exert; at the end, the sinking drift rate (least-squares slope of
//! `dy(t)` over the body's drift window) with the fit's R², and the settlement; and the
//! smallest and largest density of the body's particles.

use super::Observer;
use crate::io::plot::{write_figure, Panel, Series};
use crate::io::summary::Metric;
use crate::io::timeseries::TimeSeries;
use crate::math::Real;
use crate::particles::Kind;
use crate::rigid::measure::BodyGauge;
use crate::solver::Solver;
use std::collections::BTreeMap;
use std::path::Path;

pub struct BodyObserver {
    index: usize,
    name: String,
    gauge: BodyGauge,
    window: Option<[Real; 2]>,
    end_time: Real,
}

/// Least-squares line `y = a + b t` through the points with `t` in `[t0, t1]`: `(b, R²)`.
pub fn linear_fit(t: &[Real], y: &[Real], t0: Real, t1: Real) -> (Real, Real) {
    let pts: Vec<(Real, Real)> = t
        .iter()
        .zip(y)
        .filter(|(t, _)| **t >= t0 - 1e-12 && **t <= t1 + 1e-12)
        .map(|(a, b)| (*a, *b))
        .collect();
    let n = pts.len() as Real;
    if pts.len() < 2 {
        return (Real::NAN, Real::NAN);
    }
    let mt = pts.iter().map(|p| p.0).sum::<Real>() / n;
    let my = pts.iter().map(|p| p.1).sum::<Real>() / n;
    let stt: Real = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let sty: Real = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let syy: Real = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    let b = sty / stt;
    let r2 = if syy > 0.0 {
        (sty * sty) / (stt * syy)
    } else {
        1.0
    };
    (b, r2)
}

impl BodyObserver {
    pub fn new(
        solver_scene: &crate::scenario::Scene,
        index: usize,
        window: Option<[Real; 2]>,
        end_time: Real,
    ) -> Self {
        let b = &solver_scene.bodies.bodies[index];
        Self {
            index,
            name: b.name.clone(),
            gauge: BodyGauge::new(b),
            window,
            end_time,
        }
    }

    fn col(&self, what: &str) -> String {
        format!("{}_{}", self.name, what)
    }

    fn window(&self) -> [Real; 2] {
        self.window.unwrap_or([0.5 * self.end_time, self.end_time])
    }
}

impl Observer for BodyObserver {
    fn columns(&self) -> Vec<String> {
        [
            "dx_m",
            "dy_m",
            "dz_m",
            "tilt_deg",
            "axis_x",
            "axis_y",
            "axis_z",
            "omega_rad_s",
            "rigidity_error",
            "force_x_N",
            "force_y_N",
            "force_z_N",
            "medium_contact",
            "rho_min_kg_m3",
            "rho_max_kg_m3",
        ]
        .iter()
        .map(|c| self.col(c))
        .collect()
    }

    fn record(&self, s: &Solver) -> Vec<f64> {
        let b = &s.scene.bodies.bodies[self.index];
        let (p, slot) = (&s.scene.particles, s.slots());
        let d = self.gauge.centre(p, slot, b) - b.centre0;
        let axis = self.gauge.axis(p, slot, b);
        let f = b.contact_force;
        // Touching the medium: a medium particle inside the kernel support of a body particle.
        let kind = &p.kind;
        let touching = b.ids.iter().any(|&id| {
            let mut hit = false;
            s.for_each_neighbor(slot[id as usize], |j, _, _| hit |= kind[j] == Kind::Medium);
            hit
        });
        // The particles' density in the body's own units (the interface coupling computes them
        // at the medium's reference density): the seed's PMS lets it drift.
        let (rho_min, rho_max) =
            b.ids
                .iter()
                .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), &id| {
                    let r = b.real_density(p.rho[slot[id as usize]]);
                    (lo.min(r), hi.max(r))
                });
        vec![
            d.x,
            d.y,
            d.z,
            self.gauge.tilt_deg(&axis),
            axis.x,
            axis.y,
            axis.z,
            b.omega.norm(),
            self.gauge.rigidity_error(p, slot, b),
            f.x,
            f.y,
            f.z,
            if touching { 1.0 } else { 0.0 },
            rho_min,
            rho_max,
        ]
    }

    fn finish(
        &self,
        series: &TimeSeries,
        s: &Solver,
        out: Option<&Path>,
    ) -> Result<BTreeMap<String, Metric>, String> {
        let t = series.column("time_s").unwrap_or_default();
        let dy = series.column(&self.col("dy_m")).unwrap_or_default();
        let rig = series
            .column(&self.col("rigidity_error"))
            .unwrap_or_default();
        let tilt = series.column(&self.col("tilt_deg")).unwrap_or_default();
        let [t0, t1] = self.window();
        let (rate, r2) = linear_fit(&t, &dy, t0, t1);
        let variant = s.scene.bodies.bodies[self.index].variant.name;
        let mut m = BTreeMap::new();
        let key = |k: &str| format!("{}_{}", self.name, k);
        m.insert(key("drift_rate"), Metric::new(rate, "m/s", &format!("slope of a least-squares line through dy(t) over [{t0}, {t1}] s (variant {variant})")));
        m.insert(
            key("drift_r2"),
            Metric::new(r2, "-", "R^2 of that line (1: steady, linear sinking)"),
        );
        m.insert(
            key("settlement"),
            Metric::new(
                -dy.last().copied().unwrap_or(0.0),
                "m",
                "downward displacement of the centre at the end",
            ),
        );
        m.insert(
            key("max_rigidity_error"),
            Metric::new(
                rig.iter().copied().fold(0.0, Real::max),
                "-",
                "largest relative change of a particle distance",
            ),
        );
        m.insert(
            key("final_tilt"),
            Metric::new(
                tilt.last().copied().unwrap_or(0.0),
                "deg",
                "angle of the long axis from its initial direction at the end",
            ),
        );
        let contact = series
            .column(&self.col("medium_contact"))
            .unwrap_or_default();
        let first = t
            .iter()
            .zip(&contact)
            .find(|(_, &c)| c > 0.5)
            .map(|(&t, _)| t)
            .unwrap_or(Real::NAN);
        m.insert(key("contact_time"), Metric::new(first, "s", "first output time a medium particle is within the kernel support of the body (NaN: never)"));
        let last = |c: &str| {
            series
                .column(&self.col(c))
                .and_then(|v| v.last().copied())
                .unwrap_or(Real::NAN)
        };
        for (a, name) in ["dx_m", "dy_m", "dz_m"]
            .iter()
            .zip(["final_dx", "final_dy", "final_dz"])
        {
            let what = format!("displacement of the centre along {} at the end", &a[1..2]);
            m.insert(key(name), Metric::new(last(a), "m", &what));
        }
        let topple = toppling(last("axis_x"));
        m.insert(key("topple"), Metric::new(topple, "-", "direction of toppling at the end: +1 forwards (the long axis leans towards +x), -1 backwards, 0 upright (|axis_x| <= 0.1)"));
        let signed = tilt.last().copied().unwrap_or(Real::NAN) * last("axis_x").signum();
        m.insert(key("final_tilt_signed"), Metric::new(signed, "deg", "the final tilt, positive when the long axis leans towards +x (forwards), negative towards -x"));
        let t45 = t
            .iter()
            .zip(&tilt)
            .find(|(_, &a)| a >= 45.0)
            .map_or(Real::NAN, |(&t, _)| t);
        m.insert(
            key("time_to_45deg"),
            Metric::new(
                t45,
                "s",
                "first output time the tilt reaches 45 degrees (NaN: never)",
            ),
        );
        let fx = series.column(&self.col("force_x_N")).unwrap_or_default();
        let peak = fx.iter().fold(0.0, |m: Real, f| m.max(f.abs()));
        m.insert(key("max_force_x"), Metric::new(peak, "N", "largest |x component| over the output rows of the net pair force on the body (medium and walls)"));
        let impulse: Real = t
            .windows(2)
            .zip(fx.windows(2))
            .map(|(t, f)| 0.5 * (f[0] + f[1]) * (t[1] - t[0]))
            .sum();
        m.insert(key("impulse_x"), Metric::new(impulse, "N s", "time integral of that force's x component over the run (trapezoids over the output rows)"));
        if let Some(dir) = out {
            let panel = |what: &str, label: &str| Panel {
                title: format!("{} ({variant})", self.name),
                x_label: "time (s)".into(),
                y_label: label.into(),
                series: vec![Series::line(
                    what,
                    t.iter()
                        .copied()
                        .zip(series.column(&self.col(what)).unwrap_or_default())
                        .collect(),
                )],
            };
            let mut disp = panel("dy_m", "centre displacement (m)");
            disp.series = ["dx_m", "dy_m", "dz_m"]
                .iter()
                .map(|c| {
                    Series::line(
                        &c[..2],
                        t.iter()
                            .copied()
                            .zip(series.column(&self.col(c)).unwrap_or_default())
                            .collect(),
                    )
                })
                .collect();
            write_figure(
                &dir.join(format!("{}_motion", self.name)),
                &[disp, panel("tilt_deg", "tilt (deg)")],
            )?;
        }
        Ok(m)
    }
}

/// +1 when the long axis leans towards +x by more than 0.1 (of a unit vector), -1 towards -x, 0
/// upright; NaN without an axis.
pub fn toppling(axis_x: Real) -> Real {
    match axis_x {
        a if a > 0.1 => 1.0,
        a if a < -0.1 => -1.0,
        a if a.is_finite() => 0.0,
        _ => Real::NAN,
    }
}
