//! The worked example of docs/writing-a-model.md: a pendulum on a cart on a heaving, pitching
//! deck, with a drive force, friction, pivot damping and a gust on the bob, written as a
//! `derive::System` and emitted as a standalone crate.
//!
//! `cargo run -p derive --example cart_pendulum -- DIR` writes the crate `cart-pendulum` into
//! DIR; `cd DIR && cargo test` builds and tests it.

use derive::{
    Coordinate, CrateSpec, DynamicSymbol, Expr, Input, Load, Notes, Parameter, Prescribed, System,
    half,
};
use nalgebra::{Matrix3, Vector3};

// ANCHOR: model
/// The cart at x on a deck that heaves (z) and pitches (psi), the pendulum at angle theta from
/// the vertical: q = (x, theta).
pub fn cart_pendulum() -> System {
    // Symbols: constants, coordinates (with their rates), prescribed motions, inputs.
    let (m_c, m, l, g) = (
        Expr::parameter("m_c"),
        Expr::parameter("m"),
        Expr::parameter("l"),
        Expr::parameter("g"),
    );
    let (c, b) = (Expr::parameter("c"), Expr::parameter("b"));
    let x = DynamicSymbol::coordinate("x");
    let theta = DynamicSymbol::coordinate("theta");
    let z = DynamicSymbol::prescribed("z");
    let psi = DynamicSymbol::prescribed("psi");
    let f = Input::new("f", "N", "Drive force on the cart, along the deck");
    let w = Input::new("w", "N", "Gust on the bob, horizontal");

    // Kinematics: the deck pitched by psi about y and lifted by z; the pendulum hangs from
    // the cart, its angle measured from the vertical.
    let (sp, cp) = (psi.q.sin(), psi.q.cos());
    #[rustfmt::skip]
    let pitch = Matrix3::new(
        cp,         Expr::ZERO, sp,
        Expr::ZERO, Expr::ONE,  Expr::ZERO,
        -sp,        Expr::ZERO, cp,
    );
    let cart = pitch * Vector3::new(x.q, Expr::ZERO, Expr::ZERO)
        + Vector3::new(Expr::ZERO, Expr::ZERO, z.q);
    let bob = cart + Vector3::new(l * theta.q.sin(), Expr::ZERO, -(l * theta.q.cos()));
    let (v_cart, v_bob) = (cart.map(derive::dt), bob.map(derive::dt));

    System {
        name: "pendulum".into(),
        doc: "A pendulum on a cart on a heaving, pitching deck: q = (x, theta).".into(),
        parameters: vec![
            Parameter::new("m_c", 50.0, "kg", "Cart mass m_c"),
            Parameter::new("m", 10.0, "kg", "Bob mass m"),
            Parameter::new("l", 2.0, "m", "Rod length l"),
            Parameter::new("g", 9.81, "m/s^2", "Gravitational acceleration g"),
            Parameter::new("c", 5.0, "N s/m", "Cart friction c"),
            Parameter::new("b", 1.0, "N m s", "Pivot damping b"),
        ],
        coordinates: vec![
            Coordinate::new(x, "m", "Cart position x along the deck"),
            Coordinate::new(theta, "rad", "Pendulum angle theta from the vertical"),
        ],
        prescribed: vec![
            Prescribed::new(z, "m", "Heave z of the deck"),
            Prescribed::new(psi, "rad", "Pitch psi of the deck"),
        ],
        kinetic_energy: half() * m_c * v_cart.dot(&v_cart) + half() * m * v_bob.dot(&v_bob),
        potential_energy: m_c * g * cart.z + m * g * bob.z,
        // The drive force acts on x; friction and pivot damping are a dissipation function
        // (f_i = -dD/dq_i'); the gust is a force at the bob (Q_i = F . d bob / d q_i).
        forces: vec![f.symbol, Expr::ZERO],
        dissipation: half() * c * x.qd.powi(2) + half() * b * theta.qd.powi(2),
        loads: vec![Load::Force {
            point: bob,
            force: Vector3::new(w.symbol, Expr::ZERO, Expr::ZERO),
        }],
        inputs: vec![f, w],
        notes: Notes {
            prescribed: "The deck's motion at one instant.".into(),
            ..Notes::default()
        },
        ..Default::default()
    }
}
// ANCHOR_END: model

// ANCHOR: emit
/// The files of the crate `cart-pendulum` (paths relative to its directory).
pub fn crate_files() -> Result<Vec<derive::GeneratedFile>, derive::ModelError> {
    let spec = CrateSpec {
        package: "cart-pendulum".into(),
        doc: "A pendulum on a cart, derived by Lagrange's method.".into(),
        command: "cargo run -p derive --example cart_pendulum".into(),
        nalgebra: "0.35".into(),
    };
    Ok(derive::emit_crate(&spec, &[cart_pendulum()])?.files)
}
// ANCHOR_END: emit

#[allow(dead_code)] // the test that includes this file calls the functions above
fn main() -> std::process::ExitCode {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: cargo run -p derive --example cart_pendulum -- DIR");
        return std::process::ExitCode::FAILURE;
    };
    let files = match crate_files() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    for f in files {
        let path = std::path::Path::new(&dir).join(&f.path);
        let written = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| std::fs::write(&path, &f.contents));
        if let Err(e) = written {
            eprintln!("error: cannot write {}: {e}", path.display());
            return std::process::ExitCode::FAILURE;
        }
    }
    println!("wrote {dir}");
    std::process::ExitCode::SUCCESS
}
