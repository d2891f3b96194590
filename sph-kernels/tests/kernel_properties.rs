//! Properties every kernel must satisfy (MODEL.md section 2), checked for each kernel.

use proptest::prelude::*;
use sph_kernels::math::{Real, Vector, consts::PI, vector};
use sph_kernels::{Kernel, KernelChoice, KernelVisitor};

/// Runs a property for every kernel at support radius `h`.
fn for_each_kernel(h: Real, check: impl Fn(&dyn DynKernel)) {
    for choice in KernelChoice::ALL {
        choice
            .visit(h, Boxed(&check))
            .expect("valid support radius");
    }
}

/// Object-safe view of a kernel for the tests only.
trait DynKernel {
    fn name(&self) -> String;
    fn h(&self) -> Real;
    fn w(&self, r: Real) -> Real;
    fn w_at(&self, x: Vector) -> Real;
    fn grad(&self, x: Vector) -> Vector;
}

impl<K: Kernel> DynKernel for K {
    fn name(&self) -> String {
        format!("{self:?}")
    }
    fn h(&self) -> Real {
        self.support_radius()
    }
    fn w(&self, r: Real) -> Real {
        self.value(r)
    }
    fn w_at(&self, x: Vector) -> Real {
        self.value_at(x)
    }
    fn grad(&self, x: Vector) -> Vector {
        self.gradient(x)
    }
}

struct Boxed<'a, F: Fn(&dyn DynKernel)>(&'a F);

impl<F: Fn(&dyn DynKernel)> KernelVisitor for Boxed<'_, F> {
    type Output = ();
    fn visit<K: Kernel>(self, kernel: K) {
        (self.0)(&kernel)
    }
}

/// `int_0^h 4 pi r^2 W(r) dr` by composite Simpson with `n` intervals (even). Both kernels are
/// piecewise polynomials, so the quadrature error is far below the tolerance.
fn radial_integral(k: &dyn DynKernel, n: usize) -> Real {
    let h = k.h();
    let dr = h / n as Real;
    let f = |r: Real| 4.0 * PI * r * r * k.w(r);
    let mut sum = f(0.0) + f(h);
    for i in 1..n {
        let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += weight * f(i as Real * dr);
    }
    sum * dr / 3.0
}

/// Midpoint-rule volume integral of W over a Cartesian grid covering the support.
fn cartesian_integral(k: &dyn DynKernel, cells_per_h: usize) -> Real {
    let h = k.h();
    let d = h / cells_per_h as Real;
    let n = cells_per_h as i64;
    let mut sum = 0.0;
    for i in -n..n {
        for j in -n..n {
            for l in -n..n {
                let x = vector(
                    (i as Real + 0.5) * d,
                    (j as Real + 0.5) * d,
                    (l as Real + 0.5) * d,
                );
                sum += k.w_at(x);
            }
        }
    }
    sum * d * d * d
}

fn any_vector(scale: Real) -> impl Strategy<Value = Vector> {
    (-1.0..1.0, -1.0..1.0, -1.0..1.0)
        .prop_map(move |(x, y, z): (f64, f64, f64)| vector(x as Real, y as Real, z as Real) * scale)
}

#[test]
fn unit_integral_radial_quadrature() {
    for h in [0.05, 1.0, 3.7] {
        for_each_kernel(h, |k| {
            let integral = radial_integral(k, 2000);
            assert!(
                (integral - 1.0).abs() <= 1e-4,
                "{}: radial integral {integral}",
                k.name()
            );
        });
    }
}

#[test]
fn unit_integral_cartesian_quadrature() {
    // An independent check of the normalisation that does not rely on radial symmetry.
    for_each_kernel(0.2, |k| {
        let integral = cartesian_integral(k, 60);
        assert!(
            (integral - 1.0).abs() <= 1e-4,
            "{}: Cartesian integral {integral}",
            k.name()
        );
    });
}

/// `sum_j V_j W_ij` for the central particle of a cubic lattice of spacing `2r`, `h = 4r`.
fn lattice_sum(k: &dyn DynKernel, spacing: Real, offset: Vector) -> Real {
    let v = spacing * spacing * spacing;
    let n = (k.h() / spacing).ceil() as i64 + 1;
    let mut sum = 0.0;
    for i in -n..=n {
        for j in -n..=n {
            for l in -n..=n {
                let x = vector(i as Real, j as Real, l as Real) * spacing + offset;
                sum += v * k.w_at(x);
            }
        }
    }
    sum
}

#[test]
fn packings_agree_at_the_minimum_support() {
    // The criterion of `Kernel::MIN_SUPPORT_RATIO`: at one particle per spacing^3, the density
    // sums of the simple cubic, body-centred and face-centred lattices agree within 1%.
    use sph_kernels::LatticeSums;
    let dx: Real = 1.0;
    for choice in KernelChoice::ALL {
        let h = dx * choice.min_support_ratio();
        let sums = choice
            .visit(h, Packings { dx })
            .expect("valid support radius");
        let (lo, hi) = sums
            .iter()
            .fold((Real::MAX, Real::MIN), |(a, b), &s| (a.min(s), b.max(s)));
        assert!((hi - lo) / lo <= 0.01, "{}: {sums:?}", choice.name());
    }
    struct Packings {
        dx: Real,
    }
    impl sph_kernels::KernelVisitor for Packings {
        type Output = [Real; 3];
        fn visit<K: Kernel>(self, kernel: K) -> [Real; 3] {
            let cell = |n: Real| Vector::splat(self.dx * n.cbrt());
            [
                LatticeSums::shepard_sum_with_basis(&kernel, cell(1.0), &[Vector::ZERO]),
                LatticeSums::shepard_sum_with_basis(
                    &kernel,
                    cell(2.0),
                    &[Vector::ZERO, Vector::splat(0.5)],
                ),
                LatticeSums::shepard_sum_with_basis(
                    &kernel,
                    cell(4.0),
                    &[
                        Vector::ZERO,
                        vector(0.5, 0.5, 0.0),
                        vector(0.5, 0.0, 0.5),
                        vector(0.0, 0.5, 0.5),
                    ],
                ),
            ]
        }
    }
}

proptest! {
    #[test]
    fn symmetric_and_non_negative(x in any_vector(1.2), h in 0.01..10.0f64) {
        let h = h as Real;
        for_each_kernel(h, |k| {
            let x = x * h;
            let w = k.w_at(x);
            assert_eq!(w, k.w_at(-x), "{}", k.name());
            assert!(w >= 0.0, "{}", k.name());
            let (g, gm) = (k.grad(x), k.grad(-x));
            assert!((g + gm).length() <= 1e-12 * g.length().max(1.0), "{}", k.name());
        });
    }

    #[test]
    fn compact_support(dir in any_vector(1.0), extra in 0.0..5.0f64, h in 0.01..10.0f64) {
        prop_assume!(dir.length() > 1e-3);
        let h = h as Real;
        let x = dir.normalize() * h * (1.0 + extra as Real);
        for_each_kernel(h, |k| {
            assert_eq!(k.w_at(x), 0.0, "{}", k.name());
            assert_eq!(k.grad(x), Vector::ZERO, "{}", k.name());
        });
    }

    #[test]
    fn gradient_matches_central_difference(x in any_vector(0.98)) {
        let h: Real = 0.1;
        let x = x * h;
        // Away from the origin, where the gradient is defined.
        prop_assume!(x.length() > 0.02 * h);
        for_each_kernel(h, |k| {
            let eps = 1e-6 * h;
            let mut fd = Vector::ZERO;
            for axis in 0..3 {
                let mut e = Vector::ZERO;
                e[axis] = eps;
                fd[axis] = (k.w_at(x + e) - k.w_at(x - e)) / (2.0 * eps);
            }
            let g = k.grad(x);
            let scale = k.w(0.0) / h;
            assert!(
                (g - fd).length() <= 1e-6 * scale,
                "{}: grad {g} vs finite difference {fd} at {x}",
                k.name()
            );
        });
    }

    #[test]
    fn radial_monotone_decreasing(a in 0.0..1.0f64, b in 0.0..1.0f64) {
        let h: Real = 1.0;
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        for_each_kernel(h, |k| {
            assert!(k.w(lo as Real) >= k.w(hi as Real), "{}", k.name());
        });
    }

    #[test]
    fn lattice_sum_of_the_cubic_spline_at_any_offset(ox in 0.0..1.0f64, oy in 0.0..1.0f64, oz in 0.0..1.0f64) {
        // The Shepard sum of the cubic spline at h = 2 dx stays within 1% of one wherever the
        // point sits in the cell (its lattice quadrature is that good).
        let r: Real = 0.0125;
        let dx = 2.0 * r;
        let off = vector(ox as Real, oy as Real, oz as Real) * dx;
        KernelChoice::CubicSpline.visit(2.0 * dx, Boxed(&|k: &dyn DynKernel| {
            let s = lattice_sum(k, dx, off);
            assert!((s - 1.0).abs() <= 0.01, "{}: sum V W = {s} at offset {off}", k.name());
        }))
        .expect("valid support radius");
    }
}

/// Bad support radii are rejected by every kernel constructor, in release builds too (this
/// test runs under `--release`, where `debug_assert!` would be compiled out).
#[test]
fn constructors_reject_bad_support_radii() {
    use sph_kernels::{CubicSpline, KernelError, WendlandC2};
    for h in [
        -0.1,
        0.0,
        -0.0,
        Real::NAN,
        Real::INFINITY,
        Real::NEG_INFINITY,
    ] {
        let cubic = CubicSpline::new(h).expect_err("cubic spline accepted a bad radius");
        let wendland = WendlandC2::new(h).expect_err("Wendland C2 accepted a bad radius");
        for (err, kernel) in [(cubic, "cubic-spline"), (wendland, "wendland-c2")] {
            match &err {
                KernelError::SupportRadius { kernel: k, value } => {
                    assert_eq!(*k, kernel);
                    // The rejected value itself (NaN included), in either precision.
                    assert_eq!(format!("{value}"), format!("{h}"));
                }
                other => panic!("unexpected error {other:?}"),
            }
            let text = err.to_string();
            assert!(
                text.contains(kernel) && text.contains("support radius"),
                "{text}"
            );
        }
        for choice in KernelChoice::ALL {
            struct Never;
            impl KernelVisitor for Never {
                type Output = ();
                fn visit<K: Kernel>(self, _: K) {
                    panic!("visitor called with a bad radius");
                }
            }
            assert!(
                choice.visit(h, Never).is_err(),
                "{} at h = {h}",
                choice.name()
            );
        }
    }
    assert_eq!(CubicSpline::new(0.1).map(|k| k.support_radius()), Ok(0.1));
    assert_eq!(WendlandC2::new(0.1).map(|k| k.support_radius()), Ok(0.1));
}

#[test]
fn lattice_sums_refuse_a_spacing_they_cannot_sum_over() {
    use sph_kernels::{CubicSpline, KernelError, LatticeSums};
    let kernel = CubicSpline::new(2.0).unwrap();
    for spacing in [0.0, -1.0, sph_kernels::math::Real::NAN, 1e-3] {
        match LatticeSums::try_new(&kernel, spacing, 0.01) {
            Err(KernelError::LatticeSpacing { .. }) => {}
            other => panic!("spacing {spacing}: {:?}", other.map(|s| s.shepard)),
        }
    }
    let sums = LatticeSums::try_new(&kernel, 1.0, 0.01).expect("a lattice at h = 2 dx");
    assert_eq!(sums, LatticeSums::new(&kernel, 1.0, 0.01));
}
