//! What is measured on a body, independent of the variant: the particles' mass centre, the tilt
//! of its long axis, and the rigidity error.

use super::RigidBody;
use crate::math::{Real, Vec3};
use crate::particles::Particles;

/// Reference data for the measurements, fixed at the start.
#[derive(Clone, Debug)]
pub struct BodyGauge {
    /// Particles in the upper and lower half along the body's longest reference axis.
    upper: Vec<usize>,
    lower: Vec<usize>,
    axis0: Vec3,
    /// Indices of the extreme particles (pairs with every particle give the rigidity error).
    anchors: Vec<usize>,
    d0: Vec<Vec<Real>>,
}

fn mean(p: &Particles, slot: &[usize], b: &RigidBody, ks: &[usize]) -> Vec3 {
    ks.iter()
        .fold(Vec3::zeros(), |a, &k| a + p.pos[slot[b.ids[k] as usize]])
        / ks.len().max(1) as Real
}

impl BodyGauge {
    pub fn new(b: &RigidBody) -> Self {
        let n = b.r_ref.len();
        let ext: Vec<Real> = (0..3)
            .map(|a| b.r_ref.iter().map(|r| r[a].abs()).fold(0.0, Real::max))
            .collect();
        let long = (0..3)
            .max_by(|&a, &c| {
                ext[a]
                    .partial_cmp(&ext[c])
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(1);
        let upper: Vec<usize> = (0..n).filter(|&k| b.r_ref[k][long] > 0.0).collect();
        let lower: Vec<usize> = (0..n).filter(|&k| b.r_ref[k][long] < 0.0).collect();
        let up =
            upper.iter().fold(Vec3::zeros(), |a, &k| a + b.r_ref[k]) / upper.len().max(1) as Real;
        let lo =
            lower.iter().fold(Vec3::zeros(), |a, &k| a + b.r_ref[k]) / lower.len().max(1) as Real;
        let axis0 = (up - lo).try_normalize(1e-12).unwrap_or(Vec3::y());
        // The 8 corner-most particles: extremes of ±x ±y ±z.
        let mut anchors = Vec::new();
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let d = Vec3::new(sx, sy, sz);
                    if let Some(k) = (0..n).max_by(|&a, &c| {
                        b.r_ref[a]
                            .dot(&d)
                            .partial_cmp(&b.r_ref[c].dot(&d))
                            .unwrap_or(std::cmp::Ordering::Equal)
                    }) {
                        if !anchors.contains(&k) {
                            anchors.push(k);
                        }
                    }
                }
            }
        }
        let d0 = anchors
            .iter()
            .map(|&a| (0..n).map(|k| (b.r_ref[k] - b.r_ref[a]).norm()).collect())
            .collect();
        Self {
            upper,
            lower,
            axis0,
            anchors,
            d0,
        }
    }

    /// Mass centre of the particles now (m).
    pub fn centre(&self, p: &Particles, slot: &[usize], b: &RigidBody) -> Vec3 {
        b.ids
            .iter()
            .zip(&b.mass)
            .fold(Vec3::zeros(), |a, (&id, &m)| {
                a + p.pos[slot[id as usize]] * m
            })
            / b.total_mass
    }

    /// Unit long axis now.
    pub fn axis(&self, p: &Particles, slot: &[usize], b: &RigidBody) -> Vec3 {
        (mean(p, slot, b, &self.upper) - mean(p, slot, b, &self.lower))
            .try_normalize(1e-12)
            .unwrap_or(self.axis0)
    }

    /// Angle between the long axis now and at the start (degrees).
    pub fn tilt_deg(&self, axis: &Vec3) -> Real {
        axis.dot(&self.axis0).clamp(-1.0, 1.0).acos().to_degrees()
    }

    /// Largest relative change of a distance between an anchor particle and any other.
    pub fn rigidity_error(&self, p: &Particles, slot: &[usize], b: &RigidBody) -> Real {
        let x: Vec<Vec3> = b.ids.iter().map(|&id| p.pos[slot[id as usize]]).collect();
        let mut worst: Real = 0.0;
        for (a, &k0) in self.anchors.iter().enumerate() {
            for (k, xk) in x.iter().enumerate() {
                let d0 = self.d0[a][k];
                if d0 > 0.0 {
                    worst = worst.max(((xk - x[k0]).norm() - d0).abs() / d0);
                }
            }
        }
        worst
    }
}
