//! The README's example of the generated crate is this code: it compiles, runs, and its
//! figures are checked, so the front page cannot show an API that is gone.

use harbor_eom::{EomError, crane};
use nalgebra::Vector3;

const README: &str = include_str!("../../README.md");
const THIS: &str = include_str!("readme.rs");

fn one_model() -> Result<(), EomError> {
    let p = crane::Params::default(); // Table 1: m_t 6000 kg, m_p 20000 kg, h 10 m, l 8 m, x 5 m
    let q = Vector3::new(0.0, 0.1, -0.05); // y (m), theta (rad), delta (rad)
    let q_d = Vector3::new(0.0, 0.0, 0.2);
    let s = crane::Prescribed {
        phi: 0.02,
        phi_d: 0.01,
        psi_dd: -0.003,
        ..Default::default()
    };
    let u = crane::Inputs { f_y: 0.0 };
    let m = crane::mass_matrix(&p, &q, &s); // M(q, s)
    let c = crane::bias(&p, &q, &q_d, &s); // c = coriolis + gravity + excitation
    let q_dd = crane::accelerations(&p, &q, &q_d, &s, &u)?; // solves M q'' = f - c
    let lin = crane::linearization(&p, &q, &q_d, &s, &u)?; // x' = A x + B u + E (s, s', s'')
    assert!((m * q_dd + c).norm() < 1e-9 && lin.a.nrows() == 6);
    Ok(())
}

fn any_model() -> Result<Vec<f64>, EomError> {
    let mut model = harbor_eom::model("crane_gantry").expect("a model of the crate");
    model.set_parameter("b", 2.0e4)?; // sway damping (N m s)
    let n = model.coordinates().len(); // x, y, theta, delta
    let (q, q_d) = (vec![0.0; n], vec![0.0; n]);
    let names: Vec<&str> = model.prescribed().iter().map(|p| p.name).collect(); // x_s .. chi, l
    let mut s = vec![0.0; 3 * names.len()]; // each motion, its rate, its acceleration
    let l = names
        .iter()
        .position(|&name| name == "l")
        .expect("hoisting");
    s[3 * l] = 8.0; // rope length (m)
    let u = vec![0.0, 1.0e3]; // f_x, f_y (N)
    let mut q_dd = vec![0.0; n];
    model.accelerations(&q, &q_d, &s, &u, &mut q_dd)?;
    Ok(q_dd)
}

#[test]
fn the_examples_run() {
    one_model().expect("the crane at a regular state");
    let q_dd = any_model().expect("the gantry crane at rest");
    // A lateral push on the still gantry crane accelerates the trolley and swings the load
    // back: y'' > 0, theta'' < 0; nothing moves along x.
    assert!(
        q_dd[0].abs() < 1e-12 && q_dd[1] > 0.0 && q_dd[2] < 0.0,
        "{q_dd:?}"
    );
}

#[test]
fn the_readme_shows_this_code() {
    let normal = |s: &str| -> String {
        s.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("\n")
    };
    let this = normal(THIS);
    let start = README
        .find("## Using the generated crate")
        .expect("the README's section");
    let body = &README[start..];
    let block = &body[body.find("```rust\n").expect("a block") + 8..];
    let block = &block[..block.find("```").expect("a closed block")];
    // Each paragraph of the block is a run of lines of this file.
    for part in block.split("\n\n") {
        let part = normal(part);
        assert!(
            this.contains(&part),
            "this part of the README's example is not in tests/tests/readme.rs:\n{part}"
        );
    }
}
