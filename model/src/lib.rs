//! The container crane on the mobile harbor, written like the paper.
//!
//! Each function returns a [`System`]: the kinematics of Section 2.4 as matrices of
//! expressions, the energies (10)-(11), the coordinates and the generalized forces. The xtask
//! derives and emits every model listed in [`all`]; changing a line here and running
//! `cargo xtask regen` is all it takes to get new equations.

use derive::{Coordinate, DynamicSymbol, Expr, Input, Parameter, System, half};
use nalgebra::{Matrix4, Vector3, Vector4};

/// The symbols of the paper's Table 1 and Section 2.4.
pub struct Symbols {
    /// Trolley mass m_t.
    pub m_t: Expr,
    /// Payload (container) mass m_p.
    pub m_p: Expr,
    /// Crane height h.
    pub h: Expr,
    /// Rope length l.
    pub l: Expr,
    /// Gantry position x in the ship frame.
    pub x: Expr,
    /// Gravitational acceleration g.
    pub g: Expr,
    /// Heave z(t).
    pub z: DynamicSymbol,
    /// Roll phi(t).
    pub phi: DynamicSymbol,
    /// Pitch psi(t).
    pub psi: DynamicSymbol,
}

impl Symbols {
    /// The symbols, declared once.
    pub fn new() -> Symbols {
        Symbols {
            m_t: Expr::parameter("m_t"),
            m_p: Expr::parameter("m_p"),
            h: Expr::parameter("h"),
            l: Expr::parameter("l"),
            x: Expr::parameter("x"),
            g: Expr::parameter("g"),
            z: DynamicSymbol::prescribed("z"),
            phi: DynamicSymbol::prescribed("phi"),
            psi: DynamicSymbol::prescribed("psi"),
        }
    }

    /// The parameters with Table 1's values as defaults.
    fn table_1(&self) -> Vec<Parameter> {
        vec![
            param(self.m_t, 6000.0, "kg", "Trolley mass m_t"),
            param(self.m_p, 20000.0, "kg", "Payload (container) mass m_p"),
            param(self.h, 10.0, "m", "Crane height h above the ship's origin"),
            param(self.l, 8.0, "m", "Rope length l"),
            param(
                self.x,
                5.0,
                "m",
                "Gantry position x along the ship's x axis",
            ),
            param(self.g, 9.81, "m/s^2", "Gravitational acceleration g"),
        ]
    }

    /// The ship motions (z, phi, psi).
    fn ship(&self) -> Vec<DynamicSymbol> {
        vec![self.z, self.phi, self.psi]
    }
}

impl Default for Symbols {
    fn default() -> Self {
        Symbols::new()
    }
}

fn param(symbol: Expr, default: f64, unit: &'static str, doc: &'static str) -> Parameter {
    Parameter {
        symbol,
        default,
        unit,
        doc,
    }
}

fn int(n: i64) -> Expr {
    Expr::int(n)
}

/// Trans(z_n, z): translation along the inertial z axis.
pub fn trans_z(z: Expr) -> Matrix4<Expr> {
    let (o, i) = (int(0), int(1));
    Matrix4::new(i, o, o, o, o, i, o, o, o, o, i, z, o, o, o, i)
}

/// Rot(x_n, phi): rotation about the x axis.
pub fn rot_x(phi: Expr) -> Matrix4<Expr> {
    let (o, i) = (int(0), int(1));
    let (s, c) = (phi.sin(), phi.cos());
    Matrix4::new(i, o, o, o, o, c, -s, o, o, s, c, o, o, o, o, i)
}

/// Rot(y_n, psi): rotation about the y axis.
pub fn rot_y(psi: Expr) -> Matrix4<Expr> {
    let (o, i) = (int(0), int(1));
    let (s, c) = (psi.sin(), psi.cos());
    Matrix4::new(c, o, s, o, o, i, o, o, -s, o, c, o, o, o, o, i)
}

/// Eq. (5): T_n^s = Trans(z_n, z) Rot(y_n, psi) Rot(x_n, phi), ship frame to inertial frame.
pub fn t_ns(s: &Symbols) -> Matrix4<Expr> {
    trans_z(s.z.q) * rot_y(s.psi.q) * rot_x(s.phi.q)
}

/// Eq. (6): the trolley at (x, y, h) in the ship frame, in the inertial frame.
pub fn trolley_position(s: &Symbols, y: Expr) -> Vector3<Expr> {
    let p = t_ns(s) * Vector4::new(s.x, y, s.h, int(1));
    p.xyz()
}

/// The rope direction of eq. (7), scaled by `length`: the sway angles theta (longitudinal)
/// and delta (lateral) are measured in the inertial frame.
pub fn rope(length: Expr, theta: Expr, delta: Expr) -> Vector3<Expr> {
    Vector3::new(
        -(length * theta.cos() * delta.sin()),
        length * theta.sin(),
        -(length * theta.cos() * delta.cos()),
    )
}

/// The velocity of a point: the total time derivative of each component.
pub fn velocity(p: &Vector3<Expr>) -> Vector3<Expr> {
    p.map(derive::dt)
}

/// `|v|^2`.
fn speed_squared(v: &Vector3<Expr>) -> Expr {
    v.dot(v)
}

const SHIP_NOTE: &str = "The ship moves as prescribed: heave z, roll phi, pitch psi \
(eq. 4), with T_n^s = Trans(z) Rot(y, psi) Rot(x, phi) (eq. 5). Inertial frame: x forward, \
y toward the mother ship along the boom, z up, origin on the mean free surface.";

/// The energies of the trolley at `y` on the boom and the load hanging at (theta, delta):
/// eq. (10) `T = m_t |v_T|^2 / 2 + m_p |v_L|^2 / 2` and eq. (11) `U = g (m_t z_T + m_p z_L)`,
/// with the positions of eqs. (6)-(7).
pub fn energies(s: &Symbols, y: Expr, theta: Expr, delta: Expr) -> (Expr, Expr) {
    let p_t = trolley_position(s, y); // eq. (6)
    let p_l = p_t + rope(s.l, theta, delta); // eq. (7)
    let (v_t, v_l) = (velocity(&p_t), velocity(&p_l));
    let kinetic = half() * s.m_t * speed_squared(&v_t) + half() * s.m_p * speed_squared(&v_l);
    let potential = s.m_t * s.g * p_t.z + s.m_p * s.g * p_l.z;
    (kinetic, potential)
}

/// The paper's model: trolley free on the boom, q = (y, theta, delta), f = (f_y, 0, 0);
/// eqs. (6)-(13).
pub fn crane() -> System {
    let s = Symbols::new();
    let y = DynamicSymbol::coordinate("y");
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    let f_y = Expr::input("f_y");
    let (kinetic, potential) = energies(&s, y.q, theta.q, delta.q);
    System {
        name: "crane".into(),
        doc: format!(
            "The ship-mounted container crane with the trolley free on the boom: \
             q = (y, theta, delta).\n\n{SHIP_NOTE}\nThe trolley runs along the boom at \
             (x, y, h) in the ship frame (eq. 6); the load hangs at rope length l below it, \
             swayed by theta (longitudinal) and delta (lateral) in the inertial frame (eq. 7). \
             The force f_y drives the trolley."
        ),
        parameters: s.table_1(),
        coordinates: vec![
            coord(y, "m", "Trolley position y along the boom"),
            coord(theta, "rad", "Longitudinal sway angle theta"),
            coord(delta, "rad", "Lateral sway angle delta"),
        ],
        prescribed: s.ship(),
        inputs: vec![Input {
            symbol: f_y,
            unit: "N",
            doc: "Force f_y on the trolley along the boom",
        }],
        kinetic_energy: kinetic,
        potential_energy: potential,
        forces: vec![f_y, Expr::ZERO, Expr::ZERO],
    }
}

/// The trolley held at a fixed position y on the boom (the paper's experiment, eqs. (14)-(15)):
/// q = (theta, delta), no input; y becomes a parameter.
pub fn crane_held() -> System {
    let s = Symbols::new();
    let y = Expr::parameter("y");
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    let (kinetic, potential) = energies(&s, y, theta.q, delta.q);
    let mut parameters = s.table_1();
    parameters.push(param(y, 0.0, "m", "Held trolley position y along the boom"));
    System {
        name: "crane_held".into(),
        doc: format!(
            "The ship-mounted container crane with the trolley held (braked) at y: \
             q = (theta, delta), as in the paper's experiment (eqs. 14-15).\n\n{SHIP_NOTE}"
        ),
        parameters,
        coordinates: vec![
            coord(theta, "rad", "Longitudinal sway angle theta"),
            coord(delta, "rad", "Lateral sway angle delta"),
        ],
        prescribed: s.ship(),
        inputs: Vec::new(),
        kinetic_energy: kinetic,
        potential_energy: potential,
        forces: vec![Expr::ZERO, Expr::ZERO],
    }
}

/// The rope as a chain of `k` rigid links (k >= 1): link j has length l/k, carries the mass
/// m_p/k at its lower end, and hangs at angles (theta_j, delta_j) in the inertial frame;
/// q = (y, theta_1, delta_1, ..., theta_k, delta_k). `chain(1)` is the paper's model.
pub fn chain(k: usize) -> System {
    assert!(k >= 1, "a chain has at least one link");
    let s = Symbols::new();
    let y = DynamicSymbol::coordinate("y");
    let f_y = Expr::input("f_y");
    let p_t = trolley_position(&s, y.q);
    let kk = Expr::int(k as i64);
    let link_length = s.l / kk;
    let link_mass = s.m_p / kk;
    let v_t = velocity(&p_t);
    let mut kinetic = half() * s.m_t * speed_squared(&v_t);
    let mut potential = s.m_t * s.g * p_t.z;
    let mut coordinates = vec![coord(y, "m", "Trolley position y along the boom")];
    let mut forces = vec![f_y];
    let mut p = p_t;
    for j in 1..=k {
        let theta = DynamicSymbol::coordinate(&format!("theta_{j}"));
        let delta = DynamicSymbol::coordinate(&format!("delta_{j}"));
        p += rope(link_length, theta.q, delta.q);
        kinetic += half() * link_mass * speed_squared(&velocity(&p));
        potential += link_mass * s.g * p.z;
        coordinates.push(coord(theta, "rad", "Longitudinal angle of a link"));
        coordinates.push(coord(delta, "rad", "Lateral angle of a link"));
        forces.push(Expr::ZERO);
        forces.push(Expr::ZERO);
    }
    System {
        name: format!("chain{k}"),
        doc: format!(
            "The crane with the rope as a chain of {k} rigid links, the payload mass split \
             over the links.\n\n{SHIP_NOTE}"
        ),
        parameters: s.table_1(),
        coordinates,
        prescribed: s.ship(),
        inputs: vec![Input {
            symbol: f_y,
            unit: "N",
            doc: "Force f_y on the trolley along the boom",
        }],
        kinetic_energy: kinetic,
        potential_energy: potential,
        forces,
    }
}

fn coord(symbol: DynamicSymbol, unit: &'static str, doc: &'static str) -> Coordinate {
    Coordinate { symbol, unit, doc }
}

/// Every model whose code is checked in under `generated/`.
pub fn all() -> Vec<System> {
    vec![crane(), crane_held()]
}
