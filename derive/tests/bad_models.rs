//! A model that cannot be derived or emitted is refused at generation with an error naming
//! the model and the symbol (or the step) at fault: one case per refusal, each starting
//! from a pendulum that derives, changed in one place.

use derive::{
    Coordinate, CrateSpec, DynamicSymbol, Expr, Input, ModelError, Parameter, Prescribed, System,
    half,
};

/// A pendulum of length l on a heaving pivot z, a torque u on it: q = (theta).
fn pendulum() -> System {
    let (m, l, g) = (
        Expr::parameter("m"),
        Expr::parameter("l"),
        Expr::parameter("g"),
    );
    let theta = DynamicSymbol::coordinate("theta");
    let z = DynamicSymbol::prescribed("z");
    let u = Input::new("u", "N m", "Torque on the pendulum");
    let (x, y) = (l * theta.q.sin(), z.q - l * theta.q.cos());
    let (vx, vy) = (derive::dt(x), derive::dt(y));
    System {
        name: "pendulum".into(),
        doc: "A pendulum on a heaving pivot.".into(),
        parameters: vec![
            Parameter::new("m", 1.0, "kg", "Mass"),
            Parameter::new("l", 1.0, "m", "Length"),
            Parameter::new("g", 9.81, "m/s^2", "Gravity"),
        ],
        coordinates: vec![Coordinate::new(theta, "rad", "Angle")],
        prescribed: vec![Prescribed::new(z, "m", "Heave of the pivot")],
        forces: vec![u.symbol],
        inputs: vec![u],
        kinetic_energy: half() * m * (vx.powi(2) + vy.powi(2)),
        potential_energy: m * g * y,
        regular: vec![l],
        ..Default::default()
    }
}

fn spec() -> CrateSpec {
    CrateSpec {
        package: "bad".into(),
        doc: "A test crate.".into(),
        command: "a test".into(),
        nalgebra: "0.35".into(),
    }
}

/// The error of emitting `sys`, which must name the model, `symbol` and `fragment`.
fn refused(sys: System, symbol: &str, fragment: &str) -> ModelError {
    let e = derive::emit_crate(&spec(), &[sys]).expect_err("refused");
    let text = e.to_string();
    assert_eq!(e.model, "pendulum", "{text}");
    assert_eq!(e.symbol.as_deref(), Some(symbol), "{text}");
    assert!(
        text.contains(fragment),
        "{text:?} does not say {fragment:?}"
    );
    assert!(text.starts_with("model `pendulum`"), "{text}");
    e
}

#[test]
fn the_pendulum_itself_derives_and_emits() {
    let c = derive::emit_crate(&spec(), &[pendulum()]).expect("the base case emits");
    assert!(c.files.iter().any(|f| f.path.ends_with("pendulum.rs")));
}

#[test]
fn an_undeclared_parameter_is_named() {
    let mut sys = pendulum();
    sys.potential_energy += Expr::parameter("k") * Expr::parameter("m");
    refused(
        sys,
        "k",
        "the potential energy uses it, but the model declares no parameter",
    );
}

#[test]
fn a_symbol_used_as_another_kind_is_named() {
    let mut sys = pendulum();
    sys.potential_energy += DynamicSymbol::coordinate("l").q;
    refused(sys, "l", "declared as the parameter l");
}

#[test]
fn an_acceleration_in_a_force_is_refused() {
    let mut sys = pendulum();
    let theta = DynamicSymbol::coordinate("theta");
    sys.forces = vec![sys.forces[0] + theta.qdd];
    refused(sys, "theta_dd", "a generalized force may not depend on");
}

#[test]
fn an_input_in_the_energy_is_refused() {
    let mut sys = pendulum();
    sys.potential_energy += Expr::input("u");
    refused(
        sys,
        "u",
        "the potential energy may not depend on the input u",
    );
}

#[test]
fn a_rate_in_the_potential_energy_is_refused() {
    let mut sys = pendulum();
    sys.potential_energy += DynamicSymbol::coordinate("theta").qd;
    refused(sys, "theta_d", "the potential energy may not depend on");
}

#[test]
fn a_symbol_declared_twice_is_named() {
    let mut sys = pendulum();
    sys.parameters.push(Parameter::new(
        "theta_d",
        1.0,
        "rad/s",
        "Clashes with the rate of theta",
    ));
    refused(
        sys,
        "theta_d",
        "declared twice: as the parameter theta_d and as the rate theta_d of theta",
    );
}

#[test]
fn a_keyword_or_a_bad_identifier_is_refused() {
    let mut sys = pendulum();
    sys.parameters
        .push(Parameter::new("loop", 1.0, "1", "A keyword"));
    refused(sys, "loop", "lowercase Rust identifier");
    let mut sys = pendulum();
    sys.name = "Pendulum".into();
    let e = derive::emit_crate(&spec(), &[sys]).expect_err("refused");
    assert!(e.to_string().contains("lowercase Rust identifier"), "{e}");
}

#[test]
fn the_wrong_number_of_forces_is_refused() {
    let mut sys = pendulum();
    sys.forces.push(Expr::ZERO);
    let e = derive::emit_crate(&spec(), &[sys]).expect_err("refused");
    assert!(
        e.to_string()
            .contains("2 generalized forces for 1 coordinates"),
        "{e}"
    );
}

#[test]
fn a_coordinate_without_kinetic_energy_is_refused() {
    let mut sys = pendulum();
    let phi = DynamicSymbol::coordinate("phi");
    sys.coordinates
        .push(Coordinate::new(phi, "rad", "Carries no mass"));
    sys.forces.push(Expr::ZERO);
    sys.potential_energy += phi.q.powi(2);
    refused(sys, "phi", "appears nowhere in the kinetic energy");
}

#[test]
fn a_kinetic_energy_that_is_not_quadratic_in_the_rates_is_refused() {
    let mut sys = pendulum();
    let theta = DynamicSymbol::coordinate("theta");
    sys.kinetic_energy += theta.qd.powi(4);
    refused(
        sys,
        "theta_d",
        "the kinetic energy must be a quadratic form in the rates",
    );
}

#[test]
fn a_divisor_that_simplifies_to_zero_is_an_error_not_a_panic() {
    // sin^2 + cos^2 - 1 is not zero as built, but is once simplified
    let mut sys = pendulum();
    let theta = DynamicSymbol::coordinate("theta");
    let zero = theta.q.sin().powi(2) + theta.q.cos().powi(2) - Expr::ONE;
    sys.potential_energy += Expr::parameter("m") / zero;
    let e = refused(
        sys,
        "the equations of motion",
        "cannot be derived as written",
    );
    assert!(e.to_string().contains("division by zero"), "{e}");
}

#[test]
fn a_coefficient_beyond_128_bits_is_an_error_not_a_panic() {
    // (1 + theta + m)^200 expands into binomial coefficients of about 1e59
    let mut sys = pendulum();
    let theta = DynamicSymbol::coordinate("theta");
    sys.potential_energy += (Expr::ONE + theta.q + Expr::parameter("m")).powi(200);
    let e = refused(
        sys,
        "the equations of motion",
        "cannot be derived as written",
    );
    assert!(e.to_string().contains("128 bits"), "{e}");
}

#[test]
fn an_undeclared_symbol_in_a_regularity_condition_is_named() {
    let mut sys = pendulum();
    sys.regular.push(Expr::parameter("r"));
    refused(sys, "r", "a regularity condition uses it");
}
