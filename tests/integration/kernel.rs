//! Kernel properties: the lattice sums the design gives as exact targets, normalisation,
//! gradient antisymmetry and consistency with the value's derivative (for both kernels).
use approx::assert_relative_eq;
use sphpms::kernels::{CubicSpline, Kernel, KernelKind};
use sphpms::math::Vec3;

#[test]
fn cubic_lattice_sum_matches_the_design_targets() {
    let dx = 1.0;
    let k = CubicSpline::new(1.2 * dx, 3);
    let (mut sum, mut neighbours) = (0.0, 0);
    for i in -3i32..=3 {
        for j in -3i32..=3 {
            for l in -3i32..=3 {
                let r = Vec3::new(i as f64, j as f64, l as f64).norm() * dx;
                let w = k.w(r);
                sum += w * dx * dx * dx;
                if w > 0.0 && r > 0.0 {
                    neighbours += 1;
                }
            }
        }
    }
    assert_relative_eq!(sum, 1.00081, epsilon = 5e-6);
    assert_eq!(neighbours, 56);
    assert_relative_eq!(k.w(dx) / k.w(0.0), 0.39236, epsilon = 5e-6);
}

const KINDS: [KernelKind; 2] = [KernelKind::CubicSpline, KernelKind::WendlandC2];

#[test]
fn kernel_integrates_to_one() {
    for kind in KINDS {
        // Midpoint rule on a fine grid over the support.
        let k = Kernel::new(kind, 0.5, 3);
        let n = 80;
        let d = 2.0 * k.support() / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                for l in 0..n {
                    let x = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, l as f64 + 0.5) * d
                        - Vec3::repeat(k.support());
                    sum += k.w(x.norm()) * d * d * d;
                }
            }
        }
        assert_relative_eq!(sum, 1.0, epsilon = 1e-4);
    }
}

#[test]
fn wendland_c2_has_its_published_values() {
    // Dehnen & Aly (2012), Table 1, in s = r/h with support 2h: W(0) = 21/(16 π h³),
    // W(h) = α (1/2)⁴ 3, and zero from 2h on.
    let h = 0.3;
    let k = Kernel::new(KernelKind::WendlandC2, h, 3);
    let alpha = 21.0 / (16.0 * std::f64::consts::PI * h * h * h);
    assert_relative_eq!(k.w(0.0), alpha, max_relative = 1e-15);
    assert_relative_eq!(k.w(h), alpha * 3.0 / 16.0, max_relative = 1e-15);
    assert_eq!(k.w(2.0 * h), 0.0);
    // (dW/dr)/r at r → 0: -5 α / h².
    assert_relative_eq!(
        k.dw_dr_over_r(0.0),
        -5.0 * alpha / (h * h),
        max_relative = 1e-15
    );
}

#[test]
fn gradient_is_antisymmetric_and_the_derivative_of_w() {
    for kind in KINDS {
        let k = Kernel::new(kind, 0.3, 3);
        for &(x, y, z) in &[
            (0.1, 0.05, -0.2),
            (0.31, 0.0, 0.2),
            (-0.05, 0.4, 0.1),
            (0.0, 0.0, 0.59),
        ] {
            let xij = Vec3::new(x, y, z);
            let r = xij.norm();
            let g = k.grad(&xij, r);
            let g_back = k.grad(&(-xij), r);
            assert_relative_eq!(g, -g_back, epsilon = 1e-14);
            // Central finite difference of W along x_ij.
            let e = 1e-6;
            let fd = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            assert_relative_eq!(g.dot(&xij) / r, fd, max_relative = 1e-6);
        }
        assert_eq!(k.w(0.6), 0.0);
        assert_eq!(k.grad(&Vec3::new(0.6, 0.0, 0.0), 0.6), Vec3::zeros());
    }
}

/// `Σ_j V (x_j - x_i)_y (∇_i W_ij)_y` over lattice `sites` around particle i at the origin:
/// the SPH gradient of the linear field `y`, so the factor by which the plain SPH gradient is
/// off on that lattice (1 if exact).
fn first_moment_yy(k: &CubicSpline, sites: &[Vec3], volume: f64) -> f64 {
    sites
        .iter()
        .filter(|x| x.norm() > 0.0)
        .map(|x| {
            // x_j - x_i = x; ∇_i W_ij = x_ij F(r) with x_ij = -x.
            let grad_y = -x.y * k.dw_dr_over_r(x.norm());
            volume * x.y * grad_y
        })
        .sum()
}

#[test]
fn first_moment_of_the_gradient_on_cubic_and_fcc_lattices() {
    let dx = 1.0;
    let k = CubicSpline::new(1.2 * dx, 3);
    let cubic: Vec<Vec3> = (-4i32..=4)
        .flat_map(|i| (-4i32..=4).flat_map(move |j| (-4i32..=4).map(move |l| (i, j, l))))
        .map(|(i, j, l)| Vec3::new(i as f64, j as f64, l as f64) * dx)
        .collect();
    // Face-centred cubic of cube side 4^(1/3) Δd (one site per Δd³): half-side grid, even sums.
    let half = 0.5 * 4f64.cbrt() * dx;
    let fcc: Vec<Vec3> = (-8i32..=8)
        .flat_map(|i| (-8i32..=8).flat_map(move |j| (-8i32..=8).map(move |l| (i, j, l))))
        .filter(|(i, j, l)| (i + j + l).rem_euclid(2) == 0)
        .map(|(i, j, l)| Vec3::new(i as f64, j as f64, l as f64) * half)
        .collect();
    let m_cubic = first_moment_yy(&k, &cubic, dx * dx * dx);
    let m_fcc = first_moment_yy(&k, &fcc, dx * dx * dx);
    eprintln!("first moment: cubic {m_cubic:.4}, fcc {m_fcc:.4}");
    // The plain gradient is 1.8 % too weak on the cubic lattice and 2.0 % too strong on fcc.
    assert_relative_eq!(m_cubic, 0.9817, epsilon = 1e-4);
    assert_relative_eq!(m_fcc, 1.0205, epsilon = 1e-4);
}
