//! Observers: the measurements a scenario names. Each records columns of `timeseries.csv` at
//! every output step and, at the end, turns them into metrics and figures.
pub mod body;
pub mod dam_break;
pub mod energy;
pub mod floating;
pub mod geometry;
pub mod hydrostatic;
pub mod reference;
pub mod soil_collapse;
pub mod soil_column;

use crate::io::summary::Metric;
use crate::io::timeseries::TimeSeries;
use crate::scenario::schema;
use crate::scenario::Scene;
use crate::solver::Solver;
use std::collections::BTreeMap;
use std::path::Path;

/// A measurement of a scenario.
pub trait Observer {
    /// Column names (with units) this observer adds to `timeseries.csv`.
    fn columns(&self) -> Vec<String>;
    /// The values of those columns now: a function of the solver's state only (observers keep
    /// no state between rows, so a resumed run needs nothing from them).
    fn record(&self, solver: &Solver) -> Vec<f64>;
    /// Metrics from the whole series (and the final state); figures go to `out` if given.
    fn finish(
        &self,
        series: &TimeSeries,
        solver: &Solver,
        out: Option<&Path>,
    ) -> Result<BTreeMap<String, Metric>, String>;
}

/// The observers a scenario names, bound to its scene, and one per rigid body.
pub fn build(sc: &schema::Scenario, scene: &Scene) -> Vec<Box<dyn Observer>> {
    let mut all = named(&sc.observers, scene);
    for (k, b) in sc.bodies.iter().enumerate() {
        all.push(Box::new(body::BodyObserver::new(
            scene,
            k,
            b.drift_window,
            sc.numerics.end_time,
        )));
    }
    all
}

fn named(spec: &[schema::Observer], scene: &Scene) -> Vec<Box<dyn Observer>> {
    spec.iter()
        .map(|o| -> Box<dyn Observer> {
            match o {
                schema::Observer::HydrostaticPressure { block } => {
                    Box::new(hydrostatic::HydrostaticPressure::new(
                        scene,
                        scene.block(block).expect("validated"),
                    ))
                }
                schema::Observer::SoilCollapse { block, reference } => {
                    Box::new(soil_collapse::SoilCollapse::new(
                        scene,
                        scene.block(block).expect("validated"),
                        reference == "bui2008",
                    ))
                }
                schema::Observer::SoilColumn { block } => Box::new(soil_column::SoilColumn::new(
                    scene,
                    scene.block(block).expect("validated"),
                )),
                schema::Observer::Floating { block, body } => Box::new(floating::Floating::new(
                    scene,
                    scene.block(block).expect("validated"),
                    body,
                )),
                schema::Observer::DamBreak { block } => Box::new(dam_break::DamBreak::new(
                    scene,
                    scene.block(block).expect("validated"),
                )),
            }
        })
        .collect()
}

/// Linear interpolation of `(x, y)` samples (x increasing) at `x`; `None` outside their range.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    if xs.is_empty() || x < xs[0] || x > xs[xs.len() - 1] {
        return None;
    }
    let k = xs.partition_point(|&v| v < x).max(1).min(xs.len() - 1);
    let (x0, x1, y0, y1) = (xs[k - 1], xs[k], ys[k - 1], ys[k]);
    if x1 == x0 {
        return Some(y1);
    }
    Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
}
