//! The steady channel-flow solver against the closed forms (Newtonian Poiseuille, power law,
//! Bingham as the limit of the regularised Herschel-Bulkley law) and against the properties
//! every solution must have (stress balance, no slip, bounds by the Newtonian plateaus).

use sph_rheology::channel::{
    SteadyChannel, bingham_flow_rate, bingham_plug_half_width, bingham_velocity,
    poiseuille_velocity, power_law_flow_rate, power_law_velocity, power_law_wall_shear_rate,
    shear_rate_at_stress,
};
use sph_rheology::{
    CarreauModel, CrossModel, HerschelBulkley, Newtonian, PowerLaw, Real, ViscosityModel,
};

/// Points across the channel, walls and centre line included.
fn stations(b: Real, count: usize) -> Vec<Real> {
    (0..=count)
        .map(|i| -b + 2.0 * b * i as Real / count as Real)
        .collect()
}

fn relative_error(value: Real, exact: Real) -> Real {
    (value - exact).abs() / exact.abs()
}

#[test]
fn newtonian_channel_is_poiseuille() {
    let (b, f, nu) = (5e-4, 2e-4, 1e-6);
    let water = Newtonian::new(nu).unwrap();
    let channel = SteadyChannel::new(&water, b, f).unwrap();
    let u_max = poiseuille_velocity(0.0, b, f, nu);
    for y in stations(b, 20) {
        let err = (channel.velocity(y) - poiseuille_velocity(y, b, f, nu)).abs();
        assert!(err <= 1e-12 * u_max, "y = {y}: {err:e}");
    }
    assert!(relative_error(channel.flow_rate(), 2.0 * f * b.powi(3) / (3.0 * nu)) < 1e-12);
    assert!(relative_error(channel.wall_shear_rate(), f * b / nu) < 1e-14);
    assert_eq!(channel.velocity(b), 0.0);
    assert_eq!(channel.velocity(2.0 * b), 0.0);
}

#[test]
fn power_law_channels_match_the_closed_form() {
    let (b, f, k) = (0.01, 100.0, 5e-4);
    for n in [0.3, 0.5, 1.0, 1.5, 2.5] {
        // Bounds far outside the channel's range of viscosities.
        let fluid = PowerLaw::new(k, n, 1e-14, 1e14).unwrap();
        let channel = SteadyChannel::new(&fluid, b, f).unwrap();
        let u_max = power_law_velocity(0.0, b, f, k, n);
        let ys = stations(b, 40);
        let profile = channel.profile(&ys);
        for (&y, &u) in ys.iter().zip(&profile) {
            let exact = power_law_velocity(y, b, f, k, n);
            let err = (channel.velocity(y) - exact).abs() / u_max;
            assert!(err < 1e-10, "n = {n}, y = {y}: velocity error {err:e}");
            let err = (u - exact).abs() / u_max;
            assert!(err < 1e-10, "n = {n}, y = {y}: profile error {err:e}");
        }
        let q = channel.flow_rate();
        let err = relative_error(q, power_law_flow_rate(b, f, k, n));
        assert!(err < 1e-10, "n = {n}: flow rate error {err:e}");
        let err = relative_error(
            channel.wall_shear_rate(),
            power_law_wall_shear_rate(b, f, k, n),
        );
        assert!(err < 1e-13, "n = {n}: wall shear rate error {err:e}");
    }
}

#[test]
fn reversed_body_force_reverses_the_flow() {
    let fluid = PowerLaw::new(5e-4, 0.5, 1e-14, 1e14).unwrap();
    let forward = SteadyChannel::new(&fluid, 0.01, 100.0).unwrap();
    let backward = SteadyChannel::new(&fluid, 0.01, -100.0).unwrap();
    for y in [0.0, 0.003, -0.007] {
        assert_eq!(backward.velocity(y), -forward.velocity(y));
        let exact = power_law_velocity(y, 0.01, -100.0, 5e-4, 0.5);
        assert!((backward.velocity(y) - exact).abs() < 1e-10 * forward.max_velocity());
    }
    assert_eq!(backward.flow_rate(), -forward.flow_rate());
    assert_eq!(backward.wall_shear_rate(), forward.wall_shear_rate());
}

#[test]
fn regularised_bingham_approaches_the_ideal_plastic() {
    // Plug half-width y0 = 0.3 b; Bingham number tau_y / (nu_p F b / nu_p) = 0.3.
    let (b, f, tau, nu_p) = (1.0, 1.0, 0.3, 1.0);
    assert_eq!(bingham_plug_half_width(tau, f), 0.3);
    let u_plug = bingham_velocity(0.0, b, f, tau, nu_p);
    assert!((u_plug - 0.245).abs() < 1e-15);
    let ys = stations(b, 50);
    let mut errors = Vec::new();
    for m in [1e2, 1e3, 1e4, 1e5] {
        let fluid = HerschelBulkley::new(tau, m, nu_p, 1.0, None, 1e12).unwrap();
        let channel = SteadyChannel::new(&fluid, b, f).unwrap();
        let profile = channel.profile(&ys);
        let err = ys
            .iter()
            .zip(&profile)
            .map(|(&y, &u)| (u - bingham_velocity(y, b, f, tau, nu_p)).abs() / u_plug)
            .fold(0.0, Real::max);
        let q_err = relative_error(channel.flow_rate(), bingham_flow_rate(b, f, tau, nu_p));
        // The regularised fluid is softer than the ideal plastic: it always flows faster.
        assert!(channel.max_velocity() > u_plug);
        errors.push((m, err, q_err));
    }
    println!("m, profile error / plug speed, flow rate error: {errors:?}");
    for pair in errors.windows(2) {
        // First-order convergence in 1/m: a tenfold m takes off at least a factor 5.
        assert!(pair[1].1 < pair[0].1 / 5.0, "{errors:?}");
        assert!(pair[1].2 < pair[0].2 / 5.0, "{errors:?}");
    }
    let (_, err, q_err) = errors[errors.len() - 1];
    assert!(err < 1e-3 && q_err < 1e-3, "{errors:?}");
}

/// Properties of any steady channel solution: the shear rate carries the stress `F |y|`, the
/// velocity falls from the centre to zero at the walls with slope `-g`, the flow rate is the
/// integral of the profile, and the profile lies between the Poiseuille profiles of the
/// model's largest and smallest viscosity.
fn check_channel(model: &dyn ViscosityModel, b: Real, f: Real) {
    let channel = SteadyChannel::new(model, b, f).unwrap();
    let bounds = model.bounds();
    let ys = stations(b, 200);
    let u = channel.profile(&ys);
    let name = model.name();
    for (i, (&y, &ui)) in ys.iter().zip(&u).enumerate() {
        let g = channel.shear_rate(y);
        let stress = f * y.abs();
        assert!(
            (model.viscosity(g) * g - stress).abs() <= 1e-13 * stress.max(1e-300),
            "{name}: stress balance at y = {y}"
        );
        let slow = poiseuille_velocity(y, b, f, bounds.max);
        let fast = poiseuille_velocity(y, b, f, bounds.min);
        assert!(
            slow * (1.0 - 1e-12) <= ui && ui <= fast * (1.0 + 1e-12),
            "{name}: u({y}) = {ui} outside [{slow}, {fast}]"
        );
        if i > 0 && y <= 0.0 {
            assert!(
                ui >= u[i - 1],
                "{name}: not increasing towards the centre at {y}"
            );
        }
    }
    assert_eq!(u[0], 0.0);
    assert_eq!(u[u.len() - 1], 0.0);
    // du/dy = -g(y) for y > 0, by central differences of the solver's own velocity.
    for y in [0.2 * b, 0.5 * b, 0.9 * b] {
        let h = 1e-4 * b;
        let slope = (channel.velocity(y + h) - channel.velocity(y - h)) / (2.0 * h);
        let g = channel.shear_rate(y);
        assert!(
            relative_error(-slope, g) < 1e-5,
            "{name}: slope at {y}: {slope} vs {g}"
        );
    }
    // Q against Simpson's rule on a fine profile.
    let n = 2000;
    let h = 2.0 * b / n as Real;
    let fine: Vec<Real> = (0..=n).map(|i| -b + i as Real * h).collect();
    let uf = channel.profile(&fine);
    let simpson: Real = uf
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * v
        })
        .sum::<Real>()
        * h
        / 3.0;
    let q = channel.flow_rate();
    assert!(
        relative_error(simpson, q) < 1e-6,
        "{name}: Q {q} vs Simpson {simpson}"
    );
    assert!(
        relative_error(channel.wall_shear_rate(), channel.shear_rate(b)) == 0.0,
        "{name}: wall shear rate"
    );
}

#[test]
fn cross_and_carreau_channels_cross_their_transition() {
    // VALIDATION.md 3d: K g about 10-100 at the wall, 0 on the centre line. With nu_0 = 1e-2,
    // K = 1 s and b F = 0.05, K g at the wall is about 200 (Cross) and 25 (Carreau).
    let cross = CrossModel::new(1e-2, 1e-4, 1.0, 0.8).unwrap();
    let carreau = CarreauModel::new(1e-2, 1e-4, 1.0, 0.5, 2.0, None).unwrap();
    let (b, f) = (0.01, 5.0);
    for model in [&cross as &dyn ViscosityModel, &carreau] {
        let channel = SteadyChannel::new(model, b, f).unwrap();
        let kg = channel.wall_shear_rate();
        assert!(
            (10.0..1000.0).contains(&kg),
            "{}: K g at the wall = {kg}",
            model.name()
        );
        check_channel(model, b, f);
    }
}

#[test]
fn thickening_and_yield_stress_channels_are_consistent() {
    let carreau = CarreauModel::new(1e-3, 1e-5, 1.0, 1.5, 2.0, Some(1.0)).unwrap();
    let thick_cross = CrossModel::new(25.0, 10.0, 5.0, -10.0).unwrap();
    let hb = HerschelBulkley::new(0.2, 1e3, 0.5, 0.6, Some(1e-3), 1e4).unwrap();
    check_channel(&carreau, 0.01, 50.0);
    check_channel(&thick_cross, 1.0, 100.0);
    check_channel(&hb, 1.0, 1.0);
}

#[test]
fn non_monotone_cross_channel_takes_the_lower_branch() {
    // The project's thinning fluid: nu g decreases for K g between about 0.85 and 1.3, so
    // above a critical stress the lowest root jumps to the high-shear branch.
    let cross = CrossModel::new(25.0, 10.0, 5.0, 10.0).unwrap();
    let (b, f) = (1.0, 10.0);
    let channel = SteadyChannel::new(&cross, b, f).unwrap();
    let ys = stations(b, 400);
    let g: Vec<Real> = ys[200..].iter().map(|&y| channel.shear_rate(y)).collect();
    assert!(
        g.windows(2).all(|w| w[1] >= w[0]),
        "shear rate grows to the wall"
    );
    let jump = g.windows(2).map(|w| w[1] - w[0]).fold(0.0, Real::max);
    assert!(
        jump > 0.05,
        "the shear rate jumps across the unstable branch ({jump})"
    );
    let u = channel.profile(&ys);
    assert!(u.iter().all(|v| v.is_finite()));
    for (&y, &v) in ys.iter().zip(&u) {
        assert!(poiseuille_velocity(y, b, f, 25.0) <= v * (1.0 + 1e-12));
        assert!(v <= poiseuille_velocity(y, b, f, 10.0) * (1.0 + 1e-12));
    }
    // The stress balance holds on both sides of the jump.
    for y in [0.05, 0.5, 0.95] {
        let gy = channel.shear_rate(y);
        assert!((cross.viscosity(gy) * gy / (f * y) - 1.0).abs() < 1e-13);
    }
    assert_eq!(shear_rate_at_stress(&cross, 0.0), 0.0);
}
