//! Kernel properties: the lattice sums the design gives as exact targets, normalisation,
//! gradient antisymmetry and consistency with the value's derivative.
use approx::assert_relative_eq;
use sphpms::kernels::CubicSpline;
use sphpms::math::Vec3;

#[test]
fn cubic_lattice_sum_matches_the_design_targets() {
    let dx = 1.0;
    let k = CubicSpline::new(1.2 * dx);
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

#[test]
fn kernel_integrates_to_one() {
    // Midpoint rule on a fine grid over the support.
    let k = CubicSpline::new(0.5);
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

#[test]
fn gradient_is_antisymmetric_and_the_derivative_of_w() {
    let k = CubicSpline::new(0.3);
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
