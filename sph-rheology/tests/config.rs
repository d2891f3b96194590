//! The scene configuration: JSON round trips, the dynamic-to-kinematic conversion and the
//! errors for bad input.

use approx::assert_relative_eq;
use sph_rheology::{CrossConfig, RheologyConfig, RheologyError, Trend, Units, ViscosityModel};

/// One example per model, in kinematic units where the values are the solver's, and the
/// density that the dynamic twins below are built with.
const EXAMPLES: [&str; 7] = [
    r#"{"model": "newtonian", "units": "kinematic", "viscosity": 1e-6}"#,
    r#"{"model": "cross", "units": "kinematic", "viscosity_zero": 25.0, "viscosity_infinity": 10.0, "k": 5.0, "n": 10.0}"#,
    r#"{"model": "carreau", "units": "kinematic", "viscosity_zero": 1e-3, "viscosity_infinity": 1e-6, "k": 1.0, "n": 1.4, "a": 2.0, "viscosity_max": 0.1}"#,
    r#"{"model": "power-law", "units": "kinematic", "consistency": 5e-4, "n": 0.5, "viscosity_min": 1e-6, "viscosity_max": 1e-2}"#,
    r#"{"model": "herschel-bulkley", "units": "kinematic", "yield_stress": 7.5e-3, "regularisation": 100.0, "consistency": 1.5e-3, "n": 0.6, "viscosity_min": 1e-6, "viscosity_max": 0.75}"#,
    r#"{"model": "casson", "units": "kinematic", "yield_stress": 7.5e-3, "plastic_viscosity": 1.5e-3, "regularisation": 100.0, "viscosity_max": 0.75}"#,
    r#"{"model": "tabulated", "units": "kinematic", "points": [[0.1, 2e-2], [1.0, 8e-3], [10.0, 2e-3]]}"#,
];

const DENSITY: f64 = 1300.0;

fn parse(json: &str) -> RheologyConfig {
    serde_json::from_str(json).unwrap_or_else(|e| panic!("{json}: {e}"))
}

fn parse_error(json: &str) -> String {
    serde_json::from_str::<RheologyConfig>(json)
        .expect_err(json)
        .to_string()
}

/// The same fluid in dynamic units: every viscosity-like value times the density.
fn dynamic_twin(json: &str) -> String {
    let mut value: serde_json::Value = serde_json::from_str(json).unwrap();
    let map = value.as_object_mut().unwrap();
    map.insert("units".into(), "dynamic".into());
    for (key, v) in map.iter_mut() {
        let density_dependent = key.starts_with("viscosity")
            || matches!(
                key.as_str(),
                "consistency" | "yield_stress" | "plastic_viscosity"
            );
        if density_dependent {
            *v = (v.as_f64().unwrap() * DENSITY).into();
        }
        if key == "points" {
            for p in v.as_array_mut().unwrap() {
                let nu = p[1].as_f64().unwrap();
                p[1] = (nu * DENSITY).into();
            }
        }
    }
    value.to_string()
}

#[test]
fn examples_parse_and_round_trip() {
    for json in EXAMPLES {
        let config = parse(json);
        assert_eq!(config.units(), Units::Kinematic);
        let text = serde_json::to_string(&config).unwrap();
        assert_eq!(parse(&text), config, "{text}");
        let model = config.build(DENSITY).unwrap();
        assert_eq!(model.name(), config.model());
        let dynamic = parse(&dynamic_twin(json));
        assert_eq!(dynamic.units(), Units::Dynamic);
        assert_eq!(parse(&serde_json::to_string(&dynamic).unwrap()), dynamic);
    }
}

#[test]
fn the_brief_examples_parse() {
    let cross = parse(
        r#"{"model": "cross", "units": "kinematic", "viscosity_zero": 25.0,
            "viscosity_infinity": 10.0, "k": 5.0, "n": 10.0}"#,
    );
    assert_eq!(
        cross,
        RheologyConfig::Cross(CrossConfig {
            units: Units::Kinematic,
            viscosity_zero: 25.0,
            viscosity_infinity: 10.0,
            k: 5.0,
            n: 10.0,
        })
    );
    let power = parse(
        r#"{"model": "power-law", "units": "dynamic", "consistency": 0.5, "n": 0.5,
            "viscosity_min": 1e-3, "viscosity_max": 10.0}"#,
    );
    let model = power.build(1000.0).unwrap();
    // 0.5 Pa s^0.5 over 1000 kg/m^3 at g = 4: 2.5e-4 m^2/s.
    assert_relative_eq!(model.viscosity(4.0), 2.5e-4, max_relative = 1e-14);
    assert_eq!(model.bounds().max, 1e-2);
    let table = parse(
        r#"{"model": "tabulated", "units": "dynamic", "points": [[0.1, 20.0], [1.0, 8.0], [10.0, 2.0]]}"#,
    );
    let model = table.build(1000.0).unwrap();
    assert_eq!(model.viscosity(1.0), 8e-3);
    assert_eq!(model.trend(), Trend::Thinning);
}

#[test]
fn dynamic_and_kinematic_configurations_give_the_same_model() {
    let rates = [
        0.0, 1e-9, 1e-3, 0.05, 0.2, 0.7, 1.0, 3.0, 10.0, 150.0, 1e4, 1e8, 1e12,
    ];
    for json in EXAMPLES {
        let kinematic = parse(json).build(DENSITY).unwrap();
        let dynamic = parse(&dynamic_twin(json)).build(DENSITY).unwrap();
        assert_eq!(kinematic.name(), dynamic.name());
        assert_eq!(kinematic.trend(), dynamic.trend());
        let (bk, bd) = (kinematic.bounds(), dynamic.bounds());
        assert_relative_eq!(bk.min, bd.min, max_relative = 1e-14);
        assert_relative_eq!(bk.max, bd.max, max_relative = 1e-14);
        for g in rates {
            assert_relative_eq!(
                kinematic.viscosity(g),
                dynamic.viscosity(g),
                max_relative = 1e-13
            );
        }
    }
}

#[test]
fn carreau_exponent_defaults_to_two_and_caps_are_optional() {
    let config = parse(
        r#"{"model": "carreau", "units": "kinematic", "viscosity_zero": 1.0,
            "viscosity_infinity": 1e-3, "k": 1.0, "n": 0.5}"#,
    );
    let RheologyConfig::Carreau(c) = &config else {
        panic!("{config:?}")
    };
    assert_eq!((c.a, c.viscosity_max), (2.0, None));
    let text = serde_json::to_string(&config).unwrap();
    assert!(!text.contains("viscosity_max"), "{text}");
    let model = config.build(1.0).unwrap();
    assert_relative_eq!(
        model.viscosity(1.0),
        1e-3 + (1.0 - 1e-3) * 2f64.powf(-0.25),
        max_relative = 1e-14
    );
}

#[test]
fn unknown_fields_models_and_missing_units_are_rejected() {
    let e = parse_error(
        r#"{"model": "cross", "units": "kinematic", "viscosity0": 25.0, "viscosity_zero": 25.0,
            "viscosity_infinity": 10.0, "k": 5.0, "n": 10.0}"#,
    );
    assert!(e.contains("unknown field `viscosity0`"), "{e}");
    let e = parse_error(
        r#"{"model": "cross", "viscosity_zero": 25.0, "viscosity_infinity": 10.0, "k": 5.0, "n": 10.0}"#,
    );
    assert!(e.contains("missing field `units`"), "{e}");
    let e = parse_error(r#"{"model": "newtonian", "units": "si", "viscosity": 1.0}"#);
    assert!(e.contains("unknown variant `si`"), "{e}");
    let e = parse_error(r#"{"model": "bingham", "units": "dynamic", "viscosity": 1.0}"#);
    assert!(e.contains("unknown variant `bingham`"), "{e}");
    let e = parse_error(r#"{"units": "dynamic", "viscosity": 1.0}"#);
    assert!(e.contains("missing field `model`"), "{e}");
    let e = parse_error(
        r#"{"model": "power-law", "units": "kinematic", "consistency": 1.0, "n": 0.5, "viscosity_max": 1.0}"#,
    );
    assert!(e.contains("missing field `viscosity_min`"), "{e}");
}

#[test]
fn build_errors_name_the_field_and_quote_the_value_as_written() {
    let config = parse(
        r#"{"model": "power-law", "units": "dynamic", "consistency": -0.5, "n": 0.5,
            "viscosity_min": 1e-3, "viscosity_max": 10.0}"#,
    );
    let e = config.build(1000.0).unwrap_err();
    assert_eq!(
        e,
        RheologyError::InvalidParameter {
            model: "power-law",
            field: "consistency",
            value: -0.5,
            reason: "is not positive",
        }
    );
    assert_eq!(
        e.to_string(),
        "power-law: field `consistency`: -0.5 is not positive"
    );

    let thick = parse(
        r#"{"model": "carreau", "units": "dynamic", "viscosity_zero": 1.0,
            "viscosity_infinity": 1e-3, "k": 1.0, "n": 1.5}"#,
    );
    let e = thick.build(1000.0).unwrap_err();
    assert!(
        matches!(
            e,
            RheologyError::MissingParameter {
                model: "carreau",
                field: "viscosity_max",
                ..
            }
        ),
        "{e}"
    );

    let hb = parse(
        r#"{"model": "herschel-bulkley", "units": "kinematic", "yield_stress": 1.0,
            "regularisation": 100.0, "consistency": 1.0, "n": 0.5, "viscosity_max": 10.0}"#,
    );
    let e = hb.build(1000.0).unwrap_err().to_string();
    assert!(
        e.starts_with("herschel-bulkley: field `viscosity_min` is required when n != 1"),
        "{e}"
    );

    let unsorted =
        parse(r#"{"model": "tabulated", "units": "dynamic", "points": [[1.0, 8.0], [0.1, 20.0]]}"#);
    let e = unsorted.build(1000.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "tabulated: field `points`: point 1 (0.1, 20) does not follow the previous point: \
         shear rates must increase strictly"
    );
    let empty = parse(r#"{"model": "tabulated", "units": "kinematic", "points": []}"#);
    assert_eq!(empty.build(1.0).unwrap_err(), RheologyError::EmptyTable);
}

#[test]
fn the_density_must_be_finite_and_positive() {
    let water = parse(r#"{"model": "newtonian", "units": "dynamic", "viscosity": 1e-3}"#);
    assert_relative_eq!(
        water.build(1000.0).unwrap().viscosity(1.0),
        1e-6,
        max_relative = 1e-15
    );
    for rho in [0.0, -1000.0, f64::NAN, f64::INFINITY] {
        let e = water.build(rho).unwrap_err();
        assert!(matches!(e, RheologyError::InvalidDensity { .. }), "{e}");
        assert!(e.to_string().starts_with("density "), "{e}");
    }
    let kinematic = parse(r#"{"model": "newtonian", "units": "kinematic", "viscosity": 1e-6}"#);
    assert!(kinematic.build(0.0).is_err());
    assert_eq!(kinematic.build(1000.0).unwrap().viscosity(3.0), 1e-6);
}

#[test]
fn non_finite_parameters_are_rejected_by_the_constructors() {
    // JSON has no NaN or infinity: through the Rust constructors.
    use sph_rheology::{Casson, CrossModel, HerschelBulkley, PowerLaw};
    let e = CrossModel::new(25.0, 10.0, 5.0, f64::NAN).unwrap_err();
    assert_eq!(e.to_string(), "cross: field `n`: NaN is not finite");
    let e = PowerLaw::new(1.0, 0.5, f64::NEG_INFINITY, 1.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "power-law: field `viscosity_min`: -inf is not finite"
    );
    let e = HerschelBulkley::new(1.0, f64::NAN, 1.0, 1.0, None, 10.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "herschel-bulkley: field `regularisation`: NaN is not finite"
    );
    let e = Casson::new(1.0, 1.0, 1.0, f64::INFINITY).unwrap_err();
    assert_eq!(
        e.to_string(),
        "casson: field `viscosity_max`: inf is not finite"
    );
}

#[test]
fn models_are_shareable_trait_objects() {
    use std::sync::Arc;
    let shared: Arc<dyn ViscosityModel> = Arc::from(parse(EXAMPLES[1]).build(1.0).unwrap());
    let other = Arc::clone(&shared);
    let nu = std::thread::spawn(move || other.viscosity(0.4))
        .join()
        .unwrap();
    assert_eq!(nu, shared.viscosity(0.4));
    assert!(format!("{shared:?}").contains("CrossModel"));
}
