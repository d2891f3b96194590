//! Property tests of every viscosity model over its documented parameter ranges: finite and
//! positive viscosity for shear rates in `[0, 1e12]` (plus the extremes of the float range),
//! monotone in the direction of its trend, within its bounds, exact Newtonian limits, and no
//! overflow for exponents up to `|n| = 1000`.

use proptest::prelude::*;
use sph_rheology::{
    CarreauModel, Casson, CrossModel, HerschelBulkley, Newtonian, PowerLaw, Real, Tabulated, Trend,
    ViscosityModel,
};

/// Relative slack of the bound and monotonicity checks.
const SLACK: Real = 1e-12;

/// `10^e` with `e` uniform in `[lo, hi]`.
fn log_uniform(lo: Real, hi: Real) -> impl Strategy<Value = Real> {
    (lo..=hi).prop_map(|e: Real| (10.0 as Real).powf(e))
}

/// Shear rates in `[0, 1e12]`: rest, uniform and log-uniform over 24 decades, with
/// occasional negative values (read as magnitudes).
fn shear_rate() -> impl Strategy<Value = Real> {
    let magnitude = prop_oneof![
        1 => Just(0.0),
        3 => 0.0..=1e12,
        6 => log_uniform(-12.0, 12.0),
    ];
    (magnitude, prop::bool::weighted(0.1)).prop_map(|(g, negative)| if negative { -g } else { g })
}

/// The common properties of one model at two shear rates.
fn check(model: &dyn ViscosityModel, g1: Real, g2: Real) -> Result<(), TestCaseError> {
    let b = model.bounds();
    prop_assert!(
        b.min.is_finite() && b.max.is_finite(),
        "{model:?}: bounds {b:?}"
    );
    prop_assert!(0.0 < b.min && b.min <= b.max, "{model:?}: bounds {b:?}");
    let (lo, hi) = if g1.abs() <= g2.abs() {
        (g1, g2)
    } else {
        (g2, g1)
    };
    let (nu_lo, nu_hi) = (model.viscosity(lo), model.viscosity(hi));
    for (g, nu) in [(lo, nu_lo), (hi, nu_hi)] {
        prop_assert!(nu.is_finite() && nu > 0.0, "{model:?}: nu({g}) = {nu}");
        prop_assert!(
            b.min * (1.0 - SLACK) <= nu && nu <= b.max * (1.0 + SLACK),
            "{model:?}: nu({g}) = {nu} outside {b:?}"
        );
        prop_assert_eq!(model.viscosity(-g), nu);
    }
    match model.trend() {
        Trend::Constant => prop_assert_eq!(nu_lo, nu_hi),
        Trend::Thinning => prop_assert!(
            nu_hi <= nu_lo * (1.0 + SLACK),
            "{model:?}: thinning, but nu({lo}) = {nu_lo} < nu({hi}) = {nu_hi}"
        ),
        Trend::Thickening => prop_assert!(
            nu_hi >= nu_lo * (1.0 - SLACK),
            "{model:?}: thickening, but nu({lo}) = {nu_lo} > nu({hi}) = {nu_hi}"
        ),
        Trend::Mixed => {}
    }
    prop_assert_eq!(model.is_newtonian(), model.trend() == Trend::Constant);
    // The extremes of the float range stay finite too.
    for g in [Real::MIN_POSITIVE, Real::MAX, Real::INFINITY] {
        let nu = model.viscosity(g);
        prop_assert!(b.contains(nu), "{model:?}: nu({g}) = {nu} outside {b:?}");
    }
    Ok(())
}

/// Cross exponents: moderate, and up to `|n| = 1000`.
fn cross_exponent() -> impl Strategy<Value = Real> {
    prop_oneof![
        -12.0..=12.0,
        -1000.0..=1000.0 as Real,
        Just(0.0),
        Just(1000.0),
        Just(-1000.0)
    ]
}

/// Time constants `K` (s), zero included.
fn time_constant() -> impl Strategy<Value = Real> {
    prop_oneof![1 => Just(0.0), 9 => log_uniform(-6.0, 6.0)]
}

fn viscosity() -> impl Strategy<Value = Real> {
    log_uniform(-6.0, 3.0)
}

/// Carreau parameters `(nu_0, nu_inf, K, n, a, cap)` with the cap whenever `n > 1` and, then,
/// `nu_0 >= nu_inf`.
fn carreau_parameters() -> impl Strategy<Value = (Real, Real, Real, Real, Real, Option<Real>)> {
    (
        viscosity(),
        viscosity(),
        time_constant(),
        prop_oneof![-2.0..=4.0 as Real, -1000.0..=1000.0 as Real, Just(1.0)],
        log_uniform(-1.0, 1.0),
        prop_oneof![Just(None), log_uniform(-1.0, 6.0).prop_map(Some)],
    )
        .prop_map(|(p, q, k, n, a, cap_factor)| {
            let (nu_0, nu_inf) = if n > 1.0 {
                (p.max(q), p.min(q))
            } else {
                (p, q)
            };
            let cap_factor = if n > 1.0 {
                cap_factor.or(Some(10.0))
            } else {
                cap_factor
            };
            (
                nu_0,
                nu_inf,
                k,
                n,
                a,
                cap_factor.map(|c| c * nu_0.max(nu_inf)),
            )
        })
}

/// Floor and cap `(nu_min, nu_max)`.
fn viscosity_range() -> impl Strategy<Value = (Real, Real)> {
    (log_uniform(-9.0, 1.0), log_uniform(0.0, 9.0)).prop_map(|(lo, f)| (lo, lo * f))
}

/// Power-law indices: thinning, thickening, large, and exactly 1.
fn flow_index() -> impl Strategy<Value = Real> {
    prop_oneof![
        0.01..=3.0 as Real,
        0.001..=1000.0 as Real,
        Just(1.0),
        Just(1000.0)
    ]
}

/// A table of 1 to 20 points: shear rates growing by factors of 1.001 to 4, any viscosities.
fn table() -> impl Strategy<Value = Vec<(Real, Real)>> {
    (
        log_uniform(-6.0, 2.0),
        prop::collection::vec((log_uniform(-3.0, 0.5), log_uniform(-6.0, 3.0)), 1..20),
    )
        .prop_map(|(g0, steps)| {
            let mut g = g0;
            steps
                .into_iter()
                .map(|(dg, nu)| {
                    let point = (g, nu);
                    g += g * dg;
                    point
                })
                .collect()
        })
}

proptest! {
    #[test]
    fn newtonian(nu in log_uniform(-9.0, 6.0), g1 in shear_rate(), g2 in shear_rate()) {
        let m = Newtonian::new(nu).unwrap();
        check(&m, g1, g2)?;
        prop_assert_eq!(m.viscosity(g1), nu);
    }

    #[test]
    fn cross(
        nu_0 in viscosity(), nu_inf in viscosity(), k in time_constant(), n in cross_exponent(),
        g1 in shear_rate(), g2 in shear_rate(),
    ) {
        check(&CrossModel::new(nu_0, nu_inf, k, n).unwrap(), g1, g2)?;
    }

    #[test]
    fn cross_newtonian_limits_are_exact(
        nu_0 in viscosity(), nu_inf in viscosity(), k in time_constant(), n in cross_exponent(),
        g in shear_rate(),
    ) {
        let n0 = CrossModel::new(nu_0, nu_inf, k, 0.0).unwrap();
        prop_assert_eq!(n0.viscosity(g), (nu_0 + nu_inf) / 2.0);
        prop_assert!(n0.is_newtonian());
        if n != 0.0 {
            let k0 = CrossModel::new(nu_0, nu_inf, 0.0, n).unwrap();
            prop_assert_eq!(k0.viscosity(g), nu_0);
            prop_assert!(k0.is_newtonian());
        }
    }

    #[test]
    fn cross_plateaus_are_reached_without_overflow(
        nu_0 in viscosity(), nu_inf in viscosity(), k in log_uniform(-6.0, 6.0),
        n in prop_oneof![100.0..=1000.0 as Real, -1000.0..=-100.0 as Real],
    ) {
        let m = CrossModel::new(nu_0, nu_inf, k, n).unwrap();
        let (at_rest, sheared) = if n > 0.0 { (nu_0, nu_inf) } else { (nu_inf, nu_0) };
        prop_assert_eq!(m.viscosity(0.0), at_rest);
        // Two decades either side of 1/K, (K g)^n is beyond 1e200 or below 1e-200.
        prop_assert_eq!(m.viscosity(1e-3 / k), at_rest);
        prop_assert_eq!(m.viscosity(1e3 / k), sheared);
        let halfway = m.viscosity(1.0 / k);
        prop_assert!(((halfway - 0.5 * (nu_0 + nu_inf)) / halfway).abs() < 1e-9 * n.abs());
    }

    #[test]
    fn carreau(p in carreau_parameters(), g1 in shear_rate(), g2 in shear_rate()) {
        let (nu_0, nu_inf, k, n, a, cap) = p;
        check(&CarreauModel::new(nu_0, nu_inf, k, n, a, cap).unwrap(), g1, g2)?;
    }

    #[test]
    fn carreau_newtonian_limit_is_exact(p in carreau_parameters(), g in shear_rate()) {
        let (nu_0, nu_inf, k, _, a, cap) = p;
        let m = CarreauModel::new(nu_0, nu_inf, k, 1.0, a, cap).unwrap();
        prop_assert_eq!(m.viscosity(g), nu_0.min(cap.unwrap_or(Real::INFINITY)));
        prop_assert!(m.is_newtonian());
    }

    #[test]
    fn power_law(
        k in viscosity(), n in flow_index(), range in viscosity_range(),
        g1 in shear_rate(), g2 in shear_rate(),
    ) {
        let m = PowerLaw::new(k, n, range.0, range.1).unwrap();
        check(&m, g1, g2)?;
        if n == 1.0 {
            prop_assert_eq!(m.viscosity(g1), k.clamp(range.0, range.1));
        }
    }

    #[test]
    fn herschel_bulkley(
        tau in prop_oneof![1 => Just(0.0), 4 => log_uniform(-6.0, 3.0)],
        m in log_uniform(-3.0, 6.0), k in viscosity(), n in flow_index(),
        range in viscosity_range(), with_floor in any::<bool>(),
        g1 in shear_rate(), g2 in shear_rate(),
    ) {
        let floor = (with_floor || n != 1.0).then_some(range.0);
        let model = HerschelBulkley::new(tau, m, k, n, floor, range.1).unwrap();
        check(&model, g1, g2)?;
    }

    #[test]
    fn herschel_bulkley_newtonian_limit_is_exact(
        m in log_uniform(-3.0, 6.0), k in viscosity(), range in viscosity_range(),
        with_floor in any::<bool>(), g in shear_rate(),
    ) {
        let floor = with_floor.then_some(range.0);
        let model = HerschelBulkley::new(0.0, m, k, 1.0, floor, range.1).unwrap();
        prop_assert_eq!(model.viscosity(g), k.clamp(floor.unwrap_or(0.0), range.1));
        prop_assert!(model.is_newtonian());
    }

    #[test]
    fn casson(
        tau in prop_oneof![1 => Just(0.0), 4 => log_uniform(-6.0, 3.0)],
        nu_p in viscosity(), m in log_uniform(-3.0, 6.0), cap in log_uniform(-6.0, 9.0),
        g1 in shear_rate(), g2 in shear_rate(),
    ) {
        let model = Casson::new(tau, nu_p, m, cap).unwrap();
        check(&model, g1, g2)?;
        if tau == 0.0 {
            prop_assert_eq!(model.viscosity(g1), nu_p.min(cap));
        }
    }

    #[test]
    fn tabulated(points in table(), g1 in shear_rate(), g2 in shear_rate()) {
        let m = Tabulated::new(&points).unwrap();
        check(&m, g1, g2)?;
        for &(g, nu) in &points {
            prop_assert_eq!(m.viscosity(g), nu);
        }
    }

    #[test]
    fn tabulated_monotone_tables(
        points in table(), thinning in any::<bool>(), g1 in shear_rate(), g2 in shear_rate(),
    ) {
        let mut viscosities: Vec<Real> = points.iter().map(|p| p.1).collect();
        viscosities.sort_by(|a, b| if thinning { b.total_cmp(a) } else { a.total_cmp(b) });
        let sorted: Vec<(Real, Real)> =
            points.iter().zip(viscosities).map(|(p, nu)| (p.0, nu)).collect();
        let m = Tabulated::new(&sorted).unwrap();
        let expected = if sorted.windows(2).all(|w| w[0].1 == w[1].1) {
            Trend::Constant
        } else if thinning {
            Trend::Thinning
        } else {
            Trend::Thickening
        };
        prop_assert_eq!(m.trend(), expected);
        check(&m, g1, g2)?;
    }
}
