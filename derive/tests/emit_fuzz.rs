//! Differential fuzzing of emission: random systems (names from a pool made to clash with
//! the emitter's own: `s`, `c`, `p`, `q`, `u`, `lanes`, `s_theta`, `l_m_p`, ...) and three
//! regression models are emitted into one crate, built once with cargo, and every emitted
//! function is evaluated at random points against the engine's own evaluation of the same
//! expressions ([`derive::eval`]).
//!
//! The crate is written under cargo's temporary directory for tests and built offline with
//! the workspace's lock file, so it compiles against the same nalgebra as the project. The
//! expression arena is per thread, so each test draws the systems again (the same ones: the
//! generator is seeded) and cargo finds the crate built by the first.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use derive::{
    Coordinate, CrateSpec, DynamicSymbol, Expr, Input, Load, Parameter, Prescribed, System, eval,
    half, simplify,
};
use nalgebra::{DMatrix, DVector, Vector3};

/// Systems drawn at random, and points per system.
const SYSTEMS: usize = 200;
const POINTS: usize = 20;
/// Agreement required, relative to the magnitude of the terms of each value.
const TOLERANCE: f64 = 1e-10;

/// SplitMix64: a small deterministic generator, so every run draws the same systems.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
}

/// Names that clash with what the emitter makes: its argument names, the names of its sine
/// and cosine bindings and shared products, its fallback names, the lanes value.
const POOL: [&str; 24] = [
    "s", "c", "p", "q", "u", "x", "l_m_p", "s_theta", "c_theta", "t_0", "p0", "lanes", "theta",
    "m", "k", "b", "a", "r", "c1_0", "m11_0", "s_a", "c_a_m_b", "p1", "t",
];

/// A drawn system and the symbols its points need values for.
struct Drawn {
    system: System,
    params: Vec<Expr>,
    coords: Vec<DynamicSymbol>,
    presc: Vec<DynamicSymbol>,
    inputs: Vec<Expr>,
}

/// Draws a name not yet used by this system (derivative identifiers included).
fn draw_name(rng: &mut Rng, used: &mut Vec<String>, time_function: bool) -> String {
    loop {
        let n = POOL[rng.below(POOL.len())];
        let ids = if time_function {
            vec![n.to_string(), format!("{n}_d"), format!("{n}_dd")]
        } else {
            vec![n.to_string()]
        };
        if ids.iter().all(|id| !used.contains(id)) {
            used.extend(ids);
            return n.to_string();
        }
    }
}

/// An angle: a sum or difference of one or two symbols with small integer multipliers.
fn angle(rng: &mut Rng, syms: &[Expr]) -> Expr {
    let a = syms[rng.below(syms.len())];
    let m = [1, 1, 2, -1][rng.below(4)];
    let mut e = a * Expr::int(m);
    if rng.chance(0.6) {
        let b = syms[rng.below(syms.len())];
        e += b * Expr::int([1, -1, 2][rng.below(3)]);
    }
    e
}

/// A random expression over `syms`, with parameters `params` as divisors.
fn expr(rng: &mut Rng, syms: &[Expr], params: &[Expr], depth: u32) -> Expr {
    if depth == 0 || rng.chance(0.25) {
        return match rng.below(5) {
            0 => Expr::rational(rng.below(7) as i64 - 3, 1 + rng.below(3) as i64),
            1 | 2 => syms[rng.below(syms.len())],
            3 => angle(rng, syms).sin(),
            _ => angle(rng, syms).cos(),
        };
    }
    let d = depth - 1;
    match rng.below(7) {
        0 => expr(rng, syms, params, d) + expr(rng, syms, params, d),
        1 => expr(rng, syms, params, d) - expr(rng, syms, params, d),
        2 | 3 => expr(rng, syms, params, d) * expr(rng, syms, params, d),
        4 => expr(rng, syms, params, d).powi(1 + rng.below(3) as i32),
        5 if !params.is_empty() => expr(rng, syms, params, d) / params[rng.below(params.len())],
        _ => {
            let a = angle(rng, syms);
            let t = if rng.chance(0.5) { a.sin() } else { a.cos() };
            t.powi(1 + rng.below(2) as i32) * expr(rng, syms, params, d)
        }
    }
}

/// The terms of the normal forms of a system's energies and forces: a measure of the work
/// its derivation and emission take.
fn size(d: &Drawn) -> usize {
    let s = &d.system;
    let terms = |e: Expr| simplify(e).terms().len();
    terms(s.kinetic_energy)
        + terms(s.potential_energy)
        + s.forces.iter().map(|&f| terms(f)).sum::<usize>()
}

/// A random system of at most `MAX_TERMS` terms (larger draws are drawn again, so that the
/// test's cost stays bounded; size is not what it tests).
fn draw_system(rng: &mut Rng, index: usize) -> Drawn {
    loop {
        let d = draw_any_system(rng, index);
        if size(&d) <= MAX_TERMS {
            return d;
        }
    }
}

/// Systems with more terms than this are drawn again.
const MAX_TERMS: usize = 120;

fn draw_any_system(rng: &mut Rng, index: usize) -> Drawn {
    let mut used = Vec::new();
    let n = 1 + rng.below(3);
    let np = 1 + rng.below(3);
    let ns = rng.below(3);
    let nu = rng.below(3);
    let coords: Vec<DynamicSymbol> = (0..n)
        .map(|_| DynamicSymbol::coordinate(&draw_name(rng, &mut used, true)))
        .collect();
    let params: Vec<Expr> = (0..np)
        .map(|_| Expr::parameter(&draw_name(rng, &mut used, false)))
        .collect();
    let presc: Vec<DynamicSymbol> = (0..ns)
        .map(|_| DynamicSymbol::prescribed(&draw_name(rng, &mut used, true)))
        .collect();
    let inputs: Vec<Expr> = (0..nu)
        .map(|_| Expr::input(&draw_name(rng, &mut used, false)))
        .collect();
    // Positions over q and s (and parameters): T from their velocities plus a positive
    // diagonal, so that M is positive definite.
    let mut pos_syms: Vec<Expr> = coords.iter().map(|c| c.q).collect();
    pos_syms.extend(presc.iter().map(|s| s.q));
    pos_syms.extend(params.iter().copied());
    let mut kinetic = Expr::ZERO;
    for (i, c) in coords.iter().enumerate() {
        let k = params[i % np];
        kinetic += half() * (k * k + Expr::ONE) * c.qd.powi(2);
    }
    for _ in 0..1 + rng.below(2) {
        let p = Vector3::from_fn(|_, _| expr(rng, &pos_syms, &params, 2));
        let v = p.map(derive::dt);
        kinetic += half() * params[rng.below(np)].powi(2) * v.dot(&v);
    }
    let potential = expr(rng, &pos_syms, &params, 2);
    let mut force_syms = pos_syms.clone();
    force_syms.extend(coords.iter().map(|c| c.qd));
    force_syms.extend(presc.iter().flat_map(|s| [s.qd, s.qdd]));
    force_syms.extend(inputs.iter().copied());
    let forces = if rng.chance(0.8) {
        (0..n)
            .map(|_| {
                if rng.chance(0.3) {
                    Expr::ZERO
                } else {
                    expr(rng, &force_syms, &params, 2)
                }
            })
            .collect()
    } else {
        Vec::new()
    };
    let dissipation = if rng.chance(0.5) {
        let b = params[rng.below(np)];
        let c = coords[rng.below(n)];
        let rel = match presc.first() {
            Some(s) if rng.chance(0.5) => c.qd - s.qd,
            _ => c.qd,
        };
        half() * b * b * rel.powi(2)
    } else {
        Expr::ZERO
    };
    let mut loads = Vec::new();
    if rng.chance(0.3) {
        let point = Vector3::from_fn(|_, _| expr(rng, &pos_syms, &params, 1));
        let force = Vector3::from_fn(|_, _| expr(rng, &force_syms, &params, 1));
        loads.push(Load::Force { point, force });
    }
    let system = System {
        name: format!("fuzz{index:03}"),
        doc: format!("Random system {index}."),
        parameters: params
            .iter()
            .map(|&p| Parameter {
                symbol: p,
                default: 1.0,
                unit: "1".into(),
                doc: "a parameter".into(),
            })
            .collect(),
        coordinates: coords
            .iter()
            .map(|&c| Coordinate::new(c, "1", "a coordinate"))
            .collect(),
        prescribed: presc
            .iter()
            .map(|&s| Prescribed::new(s, "1", "a prescribed motion"))
            .collect(),
        inputs: inputs
            .iter()
            .map(|&u| Input {
                symbol: u,
                unit: "1".into(),
                doc: "an input".into(),
            })
            .collect(),
        kinetic_energy: kinetic,
        potential_energy: potential,
        forces,
        dissipation,
        loads,
        ..Default::default()
    };
    Drawn {
        system,
        params,
        coords,
        presc,
        inputs,
    }
}

/// The regression models of the three defects the fuzzing was made for.
fn regressions() -> Vec<Drawn> {
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    let y = DynamicSymbol::coordinate("y");
    let (m, g, l, b) = (
        Expr::parameter("m"),
        Expr::parameter("g"),
        Expr::parameter("l"),
        Expr::parameter("b"),
    );
    let pendulum_t = half()
        * m
        * (l * l * (theta.qd.powi(2) + (theta.q.cos() * delta.qd).powi(2)) + y.qd.powi(2));
    let pendulum_u = m * g * l * (Expr::ONE - theta.q.cos() * delta.q.cos());
    let coords = vec![y, theta, delta];
    let coordinate_list = || {
        coords
            .iter()
            .map(|&c| Coordinate::new(c, "1", "a coordinate"))
            .collect::<Vec<_>>()
    };
    let param_list = |ps: &[Expr]| {
        ps.iter()
            .map(|&p| Parameter {
                symbol: p,
                default: 1.0,
                unit: "1".into(),
                doc: "a parameter".into(),
            })
            .collect::<Vec<_>>()
    };
    // A parameter named `c`: the shared product c * delta must not take the name of the
    // cosine of delta.
    let c = Expr::parameter("c");
    let shadow_c = System {
        name: "shadow_c".into(),
        doc: "A parameter named c.".into(),
        parameters: param_list(&[m, g, l, c]),
        coordinates: coordinate_list(),
        kinetic_energy: pendulum_t,
        potential_energy: pendulum_u + c * theta.q * delta.q * y.q,
        ..Default::default()
    };
    // A parameter named `s` beside prescribed motions (the argument `s`).
    let s = Expr::parameter("s");
    let z = DynamicSymbol::prescribed("z");
    let shadow_s = System {
        name: "shadow_s".into(),
        doc: "A parameter named s.".into(),
        parameters: param_list(&[m, g, l, s]),
        coordinates: coordinate_list(),
        prescribed: vec![Prescribed::new(z, "m", "a base motion")],
        kinetic_energy: pendulum_t + half() * m * (z.qd + y.qd).powi(2),
        potential_energy: pendulum_u + s * z.q * theta.q.sin() + m * g * z.q,
        ..Default::default()
    };
    // Forces that read the parameters and rates, with an input...
    let f_y = Input {
        symbol: Expr::input("f_y"),
        unit: "N".into(),
        doc: "trolley force".into(),
    };
    let damped_forced = System {
        name: "damped_forced".into(),
        doc: "Forces (f_y, -b theta', -b delta').".into(),
        parameters: param_list(&[m, g, l, b]),
        coordinates: coordinate_list(),
        inputs: vec![f_y.clone()],
        kinetic_energy: pendulum_t,
        potential_energy: pendulum_u,
        forces: vec![f_y.symbol, -(b * theta.qd), -(b * delta.qd)],
        ..Default::default()
    };
    // ... and without any input, where no generalized force may be dropped.
    let damped = System {
        name: "damped".into(),
        doc: "Forces (0, -b theta', -b delta'), no inputs.".into(),
        parameters: param_list(&[m, g, l, b]),
        coordinates: coordinate_list(),
        kinetic_energy: pendulum_t,
        potential_energy: pendulum_u,
        forces: vec![Expr::ZERO, -(b * theta.qd), -(b * delta.qd)],
        ..Default::default()
    };
    let drawn = |system: System, params: Vec<Expr>, presc: Vec<DynamicSymbol>, inputs| Drawn {
        system,
        params,
        coords: coords.clone(),
        presc,
        inputs,
    };
    vec![
        drawn(shadow_c, vec![m, g, l, c], vec![], vec![]),
        drawn(shadow_s, vec![m, g, l, s], vec![z], vec![]),
        drawn(damped_forced, vec![m, g, l, b], vec![], vec![f_y.symbol]),
        drawn(damped, vec![m, g, l, b], vec![], vec![]),
    ]
}

/// One point: a value for every symbol of a system, in the order of [`values`].
struct Point {
    p: Vec<f64>,
    q: Vec<f64>,
    q_d: Vec<f64>,
    s: Vec<f64>,
    u: Vec<f64>,
}

fn draw_point(rng: &mut Rng, d: &Drawn) -> Point {
    Point {
        p: d.params.iter().map(|_| rng.uniform(0.5, 2.0)).collect(),
        q: d.coords.iter().map(|_| rng.uniform(-1.5, 1.5)).collect(),
        q_d: d.coords.iter().map(|_| rng.uniform(-1.0, 1.0)).collect(),
        s: d.presc
            .iter()
            .flat_map(|_| [0; 3])
            .map(|_| rng.uniform(-1.0, 1.0))
            .collect(),
        u: d.inputs.iter().map(|_| rng.uniform(-2.0, 2.0)).collect(),
    }
}

impl Point {
    fn values(&self) -> Vec<f64> {
        [&self.p, &self.q, &self.q_d, &self.s, &self.u]
            .into_iter()
            .flatten()
            .copied()
            .collect()
    }

    /// The value of each symbol for [`derive::eval`].
    fn env(&self, d: &Drawn) -> BTreeMap<String, f64> {
        let mut env = BTreeMap::new();
        let id = |e: Expr| e.as_symbol().expect("symbol").ident();
        for (e, v) in d.params.iter().zip(&self.p) {
            env.insert(id(*e), *v);
        }
        for (i, c) in d.coords.iter().enumerate() {
            env.insert(id(c.q), self.q[i]);
            env.insert(id(c.qd), self.q_d[i]);
        }
        for (k, s) in d.presc.iter().enumerate() {
            env.insert(id(s.q), self.s[3 * k]);
            env.insert(id(s.qd), self.s[3 * k + 1]);
            env.insert(id(s.qdd), self.s[3 * k + 2]);
        }
        for (e, v) in d.inputs.iter().zip(&self.u) {
            env.insert(id(*e), *v);
        }
        env
    }
}

/// The program that evaluates every function of every model at the points of `points.txt`
/// (one line per point: the model, then its values) and prints one line per function.
fn eval_program(krate: &str, drawn: &[Drawn]) -> String {
    let mut s = format!(
        "//! Evaluates the emitted functions at the points given on standard input.\n\
         use {krate}::Model;\n"
    );
    s.push_str(
        "fn main() {\n    let text = std::io::read_to_string(std::io::stdin()).unwrap();\n\
         \x20   for line in text.lines() {\n        let mut it = line.split_whitespace();\n\
         \x20       let name = it.next().unwrap();\n\
         \x20       let v: Vec<f64> = it.map(|x| x.parse().unwrap()).collect();\n\
         \x20       match name {\n",
    );
    for d in drawn {
        let _ = writeln!(s, "            \"{0}\" => {0}(&v),", d.system.name);
    }
    s.push_str("            _ => panic!(\"unknown model\"),\n        }\n    }\n}\n\n");
    s.push_str(
        "fn out(model: &str, what: &str, v: &[f64]) {\n    let mut line = format!(\"{model} {what}\");\n\
         \x20   for x in v { line.push_str(&format!(\" {x:e}\")); }\n    println!(\"{line}\");\n}\n\n",
    );
    for d in drawn {
        let sys = &d.system;
        let name = &sys.name;
        let n = d.coords.len();
        let vt = format!("nalgebra::SVector::<f64, {n}>");
        let id = |e: Expr| e.as_symbol().expect("symbol").ident();
        // The struct fields of a run of symbols starting at value index `at`.
        let fields = |syms: Vec<Expr>, at: usize| -> String {
            syms.into_iter()
                .enumerate()
                .map(|(i, e)| format!("{}: v[{}]", id(e), at + i))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let pf = fields(d.params.clone(), 0);
        let q0 = d.params.len();
        let s0 = q0 + 2 * n;
        let sf = fields(
            d.presc.iter().flat_map(|s| [s.q, s.qd, s.qdd]).collect(),
            s0,
        );
        let uf = fields(d.inputs.clone(), s0 + 3 * d.presc.len());
        let has_s = !d.presc.is_empty();
        let has_u = !d.inputs.is_empty();
        let _ = writeln!(s, "fn {name}(v: &[f64]) {{\n    use {krate}::{name} as m;");
        let _ = writeln!(s, "    let p = m::Params {{ {pf} }};");
        let _ = writeln!(
            s,
            "    let q = {vt}::from_column_slice(&v[{q0}..{}]);\n    let qd = {vt}::from_column_slice(&v[{}..{}]);",
            q0 + n,
            q0 + n,
            q0 + 2 * n
        );
        let (sa, sarg) = if has_s {
            let _ = writeln!(s, "    let s = m::Prescribed {{ {sf} }};");
            (", &s", true)
        } else {
            ("", false)
        };
        let _ = sarg;
        let ua = if has_u {
            let _ = writeln!(s, "    let u = m::Inputs {{ {uf} }};");
            ", &u"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "    out(\"{name}\", \"mass_matrix\", m::mass_matrix(&p, &q{sa}).transpose().as_slice());\n\
             \x20   out(\"{name}\", \"bias\", m::bias(&p, &q, &qd{sa}).as_slice());\n\
             \x20   out(\"{name}\", \"coriolis\", m::coriolis(&p, &q, &qd{sa}).as_slice());\n\
             \x20   out(\"{name}\", \"gravity\", m::gravity(&p, &q{sa}).as_slice());\n\
             \x20   let (mm, cc) = m::mass_matrix_and_bias(&p, &q, &qd{sa});\n\
             \x20   out(\"{name}\", \"mc_m\", mm.transpose().as_slice());\n\
             \x20   out(\"{name}\", \"mc_c\", cc.as_slice());\n\
             \x20   out(\"{name}\", \"t\", &[m::kinetic_energy(&p, &q, &qd{sa})]);\n\
             \x20   out(\"{name}\", \"u\", &[m::potential_energy(&p, &q{sa})]);"
        );
        if has_s {
            let _ = writeln!(
                s,
                "    out(\"{name}\", \"excitation\", m::excitation(&p, &q, &qd, &s).as_slice());"
            );
        }
        if !simplify(sys.dissipation).is_zero() {
            let _ = writeln!(
                s,
                "    out(\"{name}\", \"d\", &[m::dissipation(&p, &q, &qd{sa})]);"
            );
        }
        // Through the Model trait: the forces (whose arguments follow from what they read),
        // the jacobians and the accelerations.
        let _ = writeln!(
            s,
            "    let sv: Vec<f64> = v[{}..{}].to_vec();\n    let uv: Vec<f64> = v[{}..].to_vec();\n\
             \x20   let mut f = vec![0.0; {n}];\n\
             \x20   p.generalized_forces(q.as_slice(), qd.as_slice(), &sv, &uv, &mut f).unwrap();\n\
             \x20   out(\"{name}\", \"f\", &f);\n\
             \x20   let j = p.jacobians(q.as_slice(), qd.as_slice(), &sv, &uv).unwrap();\n\
             \x20   let mut jac = Vec::new();\n\
             \x20   for b in [&j.q, &j.q_d, &j.s[0], &j.s[1], &j.s[2], &j.u] {{ jac.extend(b.transpose().iter()); }}\n\
             \x20   for b in j.m_q.iter().chain(&j.m_s) {{ jac.extend(b.transpose().iter()); }}\n\
             \x20   jac.extend(j.c_minus_f.iter());\n\
             \x20   out(\"{name}\", \"jac\", &jac);\n\
             \x20   match m::accelerations(&p, &q, &qd{sa}{ua}) {{\n\
             \x20       Ok(a) => out(\"{name}\", \"acc\", a.as_slice()),\n\
             \x20       Err(e) => println!(\"{name} acc_err {{e}}\"),\n    }}\n}}\n",
            q0 + 2 * n,
            q0 + 2 * n + 3 * d.presc.len(),
            q0 + 2 * n + 3 * d.presc.len(),
        );
    }
    s
}

/// The expressions behind each printed function of a system, in the printed order.
struct Outputs {
    exprs: Vec<(&'static str, Vec<Expr>)>,
    n: usize,
}

fn outputs(d: &Drawn) -> Outputs {
    let eom = d.system.equations_of_motion().expect("the system derives");
    let mut exprs = Vec::new();
    let m: Vec<Expr> = eom.mass_matrix.iter().flatten().copied().collect();
    exprs.push(("mass_matrix", m.clone()));
    exprs.push(("bias", eom.bias.clone()));
    exprs.push(("coriolis", eom.parts.coriolis.clone()));
    exprs.push(("gravity", eom.parts.gravity.clone()));
    exprs.push(("mc_m", m));
    exprs.push(("mc_c", eom.bias.clone()));
    exprs.push(("t", vec![simplify(d.system.kinetic_energy)]));
    exprs.push(("u", vec![simplify(d.system.potential_energy)]));
    if !d.presc.is_empty() {
        exprs.push(("excitation", eom.parts.excitation.clone()));
    }
    let diss = simplify(d.system.dissipation);
    if !diss.is_zero() {
        exprs.push(("d", vec![diss]));
    }
    exprs.push(("f", eom.forcing.clone()));
    let j = eom.jacobians(&d.presc, &d.inputs);
    let mut jac = Vec::new();
    for block in [&j.q, &j.q_d, &j.s[0], &j.s[1], &j.s[2], &j.u] {
        jac.extend(block.iter().flatten().copied());
    }
    for block in j.m_q.iter().chain(&j.m_s) {
        jac.extend(block.iter().flatten().copied());
    }
    jac.extend(
        eom.bias
            .iter()
            .zip(&eom.forcing)
            .map(|(&b, &f)| simplify(b - f)),
    );
    exprs.push(("jac", jac));
    Outputs {
        exprs,
        n: d.coords.len(),
    }
}

/// What the engine says each printed function gives at a point, with the scale of each
/// value (the magnitude of the terms of its normal form: the scale of the rounding).
fn expected(d: &Drawn, o: &Outputs, pt: &Point) -> Vec<(&'static str, Vec<(f64, f64)>)> {
    let env = pt.env(d);
    let look = |s: Expr| env.get(&s.as_symbol().expect("symbol").ident()).copied();
    let value = |e: Expr| -> (f64, f64) {
        let v = eval(e, &look).expect("every symbol has a value");
        let scale: f64 = simplify(e)
            .terms()
            .iter()
            .map(|(t, c)| (c.to_f64() * eval(*t, &look).expect("known")).abs())
            .sum();
        (v, scale.max(v.abs()))
    };
    let mut out: Vec<(&'static str, Vec<(f64, f64)>)> = o
        .exprs
        .iter()
        .map(|(what, es)| (*what, es.iter().map(|&e| value(e)).collect()))
        .collect();
    let get = |what: &str| -> Vec<(f64, f64)> {
        out.iter()
            .find(|(w, _)| *w == what)
            .expect("computed")
            .1
            .clone()
    };
    let (m, c, f) = (get("mass_matrix"), get("bias"), get("f"));
    let n = o.n;
    // q'' from the engine's M, c and f, solved here by Cholesky; the scale is the bound of
    // |dx| <= |M^-1| (|db| + |dM| |x|) for perturbations of the size of the terms.
    let mm = DMatrix::from_fn(n, n, |i, k| m[i * n + k].0);
    let rhs = DVector::from_fn(n, |i, _| f[i].0 - c[i].0);
    let scale_b: f64 = (0..n).map(|i| f[i].1 + c[i].1).fold(0.0, f64::max);
    let scale_m: f64 = m.iter().map(|v| v.1).fold(0.0, f64::max);
    if let (Some(ch), Some(inv)) = (mm.clone().cholesky(), mm.clone().try_inverse()) {
        let a = ch.solve(&rhs);
        let x_max = a.amax();
        let bound = inv.norm() * (scale_b + scale_m * x_max);
        out.push(("acc", a.iter().map(|&x| (x, bound.max(x.abs()))).collect()));
    }
    out
}

struct Built {
    drawn: Vec<Drawn>,
    points: Vec<(usize, Point)>,
    /// Printed lines: (model, function) -> values, per point in order.
    printed: Vec<(String, String, Vec<f64>)>,
    build_seconds: f64,
    emit_seconds: f64,
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("derive lives in the workspace")
        .to_path_buf()
}

/// Emits `drawn` as the crate `name`, builds it, and evaluates every function at `POINTS`
/// random points per system.
fn build(name: &str, drawn: Vec<Drawn>, rng: &mut Rng) -> Built {
    let systems: Vec<System> = drawn.iter().map(|d| d.system.clone()).collect();
    let t_emit = std::time::Instant::now();
    let krate = derive::emit_crate(
        &CrateSpec {
            package: name.into(),
            doc: "Random systems of the emission fuzz test.".into(),
            command: "cargo test -p derive --test emit_fuzz".into(),
            nalgebra: "0.35".into(),
        },
        &systems,
    )
    .unwrap_or_else(|e| panic!("a drawn system does not emit: {e}"));
    let emit_seconds = t_emit.elapsed().as_secs_f64();
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let dir = tmp.join(name);
    for f in &krate.files {
        let path = dir.join(&f.path);
        std::fs::create_dir_all(path.parent().expect("a parent")).expect("create dir");
        // Unchanged files keep their modification time, so a rerun rebuilds nothing.
        if std::fs::read_to_string(&path).ok().as_deref() != Some(&f.contents) {
            std::fs::write(&path, &f.contents).expect("write");
        }
    }
    let program = eval_program(&name.replace('-', "_"), &drawn);
    let main = dir.join("src/bin/eval.rs");
    std::fs::create_dir_all(main.parent().expect("a parent")).expect("create dir");
    if std::fs::read_to_string(&main).ok().as_deref() != Some(&program) {
        std::fs::write(&main, &program).expect("write");
    }
    let lock = std::fs::read(workspace_root().join("Cargo.lock")).expect("the workspace lock");
    if std::fs::read(dir.join("Cargo.lock")).ok().as_deref() != Some(&lock) {
        std::fs::write(dir.join("Cargo.lock"), &lock).expect("write");
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let t = std::time::Instant::now();
    let status = Command::new(&cargo)
        .args([
            "build",
            "--offline",
            "--quiet",
            "--bin",
            "eval",
            "--manifest-path",
        ])
        .arg(dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", tmp.join("emit-target"))
        .output()
        .expect("cargo runs");
    let build_seconds = t.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert!(
        status.status.success(),
        "the emitted crate does not build: {}\n{stderr}",
        status.status
    );
    // Emitted code is read in reviews and built in users' crates, some with -D warnings:
    // rustc has nothing to say about it (cargo replays the warnings of a cached build).
    assert!(
        !stderr.contains("warning"),
        "rustc warns about the emitted crate:\n{stderr}"
    );
    let mut points = Vec::new();
    let mut input = String::new();
    for (k, d) in drawn.iter().enumerate() {
        for _ in 0..POINTS {
            let pt = draw_point(rng, d);
            let vals: Vec<String> = pt.values().iter().map(|v| format!("{v:e}")).collect();
            let _ = writeln!(input, "{} {}", d.system.name, vals.join(" "));
            points.push((k, pt));
        }
    }
    let mut child = Command::new(tmp.join("emit-target/debug/eval"))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the evaluator runs");
    use std::io::Write;
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write points");
    let output = child.wait_with_output().expect("the evaluator ends");
    assert!(output.status.success(), "the evaluator failed");
    let printed = String::from_utf8(output.stdout)
        .expect("utf-8")
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace();
            let model = it.next().expect("model").to_string();
            let what = it.next().expect("function").to_string();
            let vals = it.map(|x| x.parse().unwrap_or(f64::NAN)).collect();
            (model, what, vals)
        })
        .collect();
    Built {
        drawn,
        points,
        printed,
        build_seconds,
        emit_seconds,
    }
}

/// The printed lines of each point, in the order of the points: every block ends with the
/// accelerations (`acc`, or `acc_err` with the error).
fn blocks(printed: &[(String, String, Vec<f64>)]) -> Vec<BTreeMap<&str, &Vec<f64>>> {
    let mut out = Vec::new();
    let mut block = BTreeMap::new();
    for (_, what, values) in printed {
        block.insert(what.as_str(), values);
        if what == "acc" || what == "acc_err" {
            out.push(std::mem::take(&mut block));
        }
    }
    out
}

/// Compares the printed values of the models whose name satisfies `which`; returns the
/// worst error relative to the scale, and the number of values compared.
fn compare(b: &Built, which: &dyn Fn(&str) -> bool) -> (f64, usize) {
    let blocks = blocks(&b.printed);
    assert_eq!(
        blocks.len(),
        b.points.len(),
        "one block of output per point"
    );
    let mut worst = 0.0f64;
    let mut count = 0;
    let mut cache: BTreeMap<usize, Outputs> = BTreeMap::new();
    for ((k, pt), got) in b.points.iter().zip(&blocks) {
        let d = &b.drawn[*k];
        if !which(&d.system.name) {
            continue;
        }
        let o = cache.entry(*k).or_insert_with(|| outputs(d));
        for (what, values) in expected(d, o, pt) {
            let g = got.get(what).unwrap_or_else(|| {
                panic!(
                    "{}: no output `{what}` (accelerations failed?)",
                    d.system.name
                )
            });
            assert_eq!(g.len(), values.len(), "{} {what}: length", d.system.name);
            for (i, (&gv, &(wv, scale))) in g.iter().zip(&values).enumerate() {
                let err = (gv - wv).abs() / scale.max(1e-300);
                assert!(
                    err <= TOLERANCE,
                    "{} {what}[{i}]: emitted {gv:e}, engine {wv:e} (scale {scale:e})",
                    d.system.name
                );
                worst = worst.max(err);
                count += 1;
            }
        }
    }
    (worst, count)
}

#[test]
fn random_systems_emit_what_the_engine_evaluates() {
    let mut rng = Rng(0x5eed_f022);
    let drawn: Vec<Drawn> = (0..SYSTEMS).map(|i| draw_system(&mut rng, i)).collect();
    let b = build("emit-fuzz", drawn, &mut rng);
    let (worst, count) = compare(&b, &|name| name.starts_with("fuzz"));
    println!(
        "{SYSTEMS} random systems x {POINTS} points: {count} values, worst relative \
         difference {worst:.2e}; derived and emitted in {:.1} s, built in {:.1} s",
        b.emit_seconds, b.build_seconds
    );
    assert!(count > SYSTEMS * POINTS * 10);
}

/// The regression models, built as a crate of their own (their own thread's arena).
fn regressions_built() -> Built {
    build("emit-regressions", regressions(), &mut Rng(0x0e55_10e5))
}

#[test]
fn a_parameter_named_c_does_not_shadow_a_cosine() {
    let (worst, count) = compare(&regressions_built(), &|name| name == "shadow_c");
    assert!(count > 0 && worst <= TOLERANCE);
}

#[test]
fn a_parameter_named_s_beside_prescribed_motions_compiles_and_is_right() {
    let (worst, count) = compare(&regressions_built(), &|name| name == "shadow_s");
    assert!(count > 0 && worst <= TOLERANCE);
}

#[test]
fn forces_of_the_state_compile_and_are_never_dropped() {
    let (worst, count) = compare(&regressions_built(), &|name| {
        name == "damped_forced" || name == "damped"
    });
    assert!(count > 0 && worst <= TOLERANCE);
    // The damping acts in the accelerations: with theta' != 0 and b > 0 the emitted
    // accelerations differ from those without it (checked against the engine above, whose
    // f includes -b theta').
    let eom = regressions()
        .into_iter()
        .find(|d| d.system.name == "damped")
        .expect("the model")
        .system
        .equations_of_motion()
        .expect("derives");
    assert!(!eom.forcing[1].is_zero() && !eom.forcing[2].is_zero());
}
