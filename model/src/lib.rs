//! The container crane on the mobile harbor, written like the paper.
//!
//! Each function returns a [`System`]: the kinematics of Section 2.4 as matrices of
//! expressions, the energies (10)-(11), the coordinates and the generalized forces. The xtask
//! derives and emits every model listed in [`all`]; changing a line here and running
//! `cargo xtask regen` is all it takes to get new equations.

use derive::{Coordinate, DynamicSymbol, Expr, Input, Notes, Parameter, Prescribed, System, half};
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

    /// The parameters with Table 1's values as defaults (without the rope length when it is
    /// prescribed, without the gantry position when it is a coordinate).
    fn table_1(&self, with_l: bool, with_x: bool) -> Vec<Parameter> {
        let mut p = vec![
            param(self.m_t, 6000.0, "kg", "Trolley mass m_t"),
            param(self.m_p, 20000.0, "kg", "Payload (container) mass m_p"),
            param(self.h, 10.0, "m", "Crane height h above the ship's origin"),
        ];
        if with_l {
            p.push(param(self.l, 8.0, "m", "Rope length l"));
        }
        if with_x {
            p.push(param(
                self.x,
                5.0,
                "m",
                "Gantry position x along the ship's x axis",
            ));
        }
        p.push(param(self.g, 9.81, "m/s^2", "Gravitational acceleration g"));
        p
    }

    /// The ship motions (z, phi, psi) of eq. (4).
    fn ship(&self) -> Vec<Prescribed> {
        vec![
            Prescribed::new(self.z, "m", "Heave z of the ship, up"),
            Prescribed::new(self.phi, "rad", "Roll phi of the ship, about its x axis"),
            Prescribed::new(self.psi, "rad", "Pitch psi of the ship, about its y axis"),
        ]
    }
}

impl Default for Symbols {
    fn default() -> Self {
        Symbols::new()
    }
}

fn param(symbol: Expr, default: f64, unit: &str, doc: &str) -> Parameter {
    Parameter {
        symbol,
        default,
        unit: unit.into(),
        doc: doc.into(),
    }
}

fn int(n: i64) -> Expr {
    Expr::int(n)
}

/// Trans(x, y, z): translation in the inertial frame.
pub fn trans(x: Expr, y: Expr, z: Expr) -> Matrix4<Expr> {
    let (o, i) = (int(0), int(1));
    Matrix4::new(i, o, o, x, o, i, o, y, o, o, i, z, o, o, o, i)
}

/// Trans(z_n, z): translation along the inertial z axis.
pub fn trans_z(z: Expr) -> Matrix4<Expr> {
    trans(int(0), int(0), z)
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

/// Rot(z_n, chi): rotation about the z axis (yaw).
pub fn rot_z(chi: Expr) -> Matrix4<Expr> {
    let (o, i) = (int(0), int(1));
    let (s, c) = (chi.sin(), chi.cos());
    Matrix4::new(c, -s, o, o, s, c, o, o, o, o, i, o, o, o, o, i)
}

/// Eq. (5): T_n^s = Trans(z_n, z) Rot(y_n, psi) Rot(x_n, phi), ship frame to inertial frame.
pub fn t_ns(s: &Symbols) -> Matrix4<Expr> {
    trans_z(s.z.q) * rot_y(s.psi.q) * rot_x(s.phi.q)
}

/// Eq. (6): the trolley at (x, y, h) in the ship frame `t`, in the inertial frame.
pub fn trolley_position(t: &Matrix4<Expr>, x: Expr, y: Expr, h: Expr) -> Vector3<Expr> {
    let p = t * Vector4::new(x, y, h, int(1));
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

/// The prose of the crane models' generated documentation.
fn crane_notes(motion: &str) -> Notes {
    Notes {
        prescribed: format!(
            "The prescribed motion at one instant: {motion}, each with its first and second \
             time derivative (SI units, angles in radians). `Default` is the ship still and \
             level."
        ),
        singular:
            "theta = +-90 deg, the load level with the trolley, or a non-positive mass, or a \
                   rope of zero length"
                .into(),
        kinetic_energy: "Eq. (10), in J, in the inertial frame.".into(),
        potential_energy: "Eq. (11), in J, zero at the mean free surface.".into(),
        excitation: "the ship's motion".into(),
    }
}

/// The energies of the trolley at `p_t` and the load hanging from it at rope length
/// `length` and angles (theta, delta): eq. (10) `T = m_t |v_T|^2 / 2 + m_p |v_L|^2 / 2` and
/// eq. (11) `U = g (m_t z_T + m_p z_L)`, with the load at eq. (7).
fn trolley_and_load(
    s: &Symbols,
    p_t: Vector3<Expr>,
    length: Expr,
    theta: Expr,
    delta: Expr,
) -> (Expr, Expr) {
    let p_l = p_t + rope(length, theta, delta); // eq. (7)
    let (v_t, v_l) = (velocity(&p_t), velocity(&p_l));
    let kinetic = half() * s.m_t * speed_squared(&v_t) + half() * s.m_p * speed_squared(&v_l);
    let potential = s.m_t * s.g * p_t.z + s.m_p * s.g * p_l.z;
    (kinetic, potential)
}

/// The energies of the paper's crane with the trolley at `y` on the boom and the load at
/// (theta, delta): eqs. (6), (7), (10), (11).
pub fn energies(s: &Symbols, y: Expr, theta: Expr, delta: Expr) -> (Expr, Expr) {
    let p_t = trolley_position(&t_ns(s), s.x, y, s.h); // eq. (6)
    trolley_and_load(s, p_t, s.l, theta, delta)
}

fn trolley_force() -> Input {
    Input::new("f_y", "N", "Force f_y on the trolley along the boom")
}

/// The paper's model: trolley free on the boom, q = (y, theta, delta), f = (f_y, 0, 0);
/// eqs. (6)-(13).
pub fn crane() -> System {
    let s = Symbols::new();
    let y = DynamicSymbol::coordinate("y");
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    let f_y = trolley_force();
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
        parameters: s.table_1(true, true),
        coordinates: vec![
            coord(y, "m", "Trolley position y along the boom"),
            coord(theta, "rad", "Longitudinal sway angle theta"),
            coord(delta, "rad", "Lateral sway angle delta"),
        ],
        prescribed: s.ship(),
        forces: vec![f_y.symbol, Expr::ZERO, Expr::ZERO],
        inputs: vec![f_y],
        kinetic_energy: kinetic,
        potential_energy: potential,
        regular: vec![theta.q.cos()],
        notes: crane_notes("heave z (m, up), roll phi (rad, about x), pitch psi (rad, about y)"),
        ..Default::default()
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
    let mut parameters = s.table_1(true, true);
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
        kinetic_energy: kinetic,
        potential_energy: potential,
        regular: vec![theta.q.cos()],
        notes: crane_notes("heave z (m, up), roll phi (rad, about x), pitch psi (rad, about y)"),
        ..Default::default()
    }
}

/// The ship's six motions of crane6, in WAMIT's order: surge x_s, sway y_s, heave z, roll
/// phi, pitch psi, yaw chi.
pub struct ShipMotion6 {
    /// Surge x_s(t).
    pub x_s: DynamicSymbol,
    /// Sway y_s(t).
    pub y_s: DynamicSymbol,
    /// Heave z(t).
    pub z: DynamicSymbol,
    /// Roll phi(t).
    pub phi: DynamicSymbol,
    /// Pitch psi(t).
    pub psi: DynamicSymbol,
    /// Yaw chi(t).
    pub chi: DynamicSymbol,
}

impl ShipMotion6 {
    /// The symbols, declared once.
    pub fn new() -> ShipMotion6 {
        ShipMotion6 {
            x_s: DynamicSymbol::prescribed("x_s"),
            y_s: DynamicSymbol::prescribed("y_s"),
            z: DynamicSymbol::prescribed("z"),
            phi: DynamicSymbol::prescribed("phi"),
            psi: DynamicSymbol::prescribed("psi"),
            chi: DynamicSymbol::prescribed("chi"),
        }
    }

    /// T_n^s = Trans(x_s, y_s, z) Rot(z, chi) Rot(y, psi) Rot(x, phi): eq. (5) with surge,
    /// sway and yaw.
    pub fn transform(&self) -> Matrix4<Expr> {
        trans(self.x_s.q, self.y_s.q, self.z.q)
            * rot_z(self.chi.q)
            * rot_y(self.psi.q)
            * rot_x(self.phi.q)
    }

    fn declared(&self) -> Vec<Prescribed> {
        vec![
            Prescribed::new(self.x_s, "m", "Surge x_s of the ship, forward"),
            Prescribed::new(self.y_s, "m", "Sway y_s of the ship, to port"),
            Prescribed::new(self.z, "m", "Heave z of the ship, up"),
            Prescribed::new(self.phi, "rad", "Roll phi of the ship, about its x axis"),
            Prescribed::new(self.psi, "rad", "Pitch psi of the ship, about its y axis"),
            Prescribed::new(self.chi, "rad", "Yaw chi of the ship, about its z axis"),
        ]
    }
}

impl Default for ShipMotion6 {
    fn default() -> Self {
        ShipMotion6::new()
    }
}

/// The real crane: the ship in all six motions, T_n^s = Trans(x_s, y_s, z) Rot(z, chi)
/// Rot(y, psi) Rot(x, phi); the rope length l(t) prescribed (hoisting: l' and l'' enter); the
/// sway damped by D = b (theta'^2 + delta'^2) / 2; the trolley free on the boom, driven by
/// f_y. q = (y, theta, delta). With x_s = y_s = chi = 0, l constant and b = 0 it is `crane`.
pub fn crane6() -> System {
    let s = Symbols::new();
    let ship = ShipMotion6::new();
    let l = DynamicSymbol::prescribed("l");
    let b = Expr::parameter("b");
    let y = DynamicSymbol::coordinate("y");
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    let f_y = trolley_force();
    let p_t = trolley_position(&ship.transform(), s.x, y.q, s.h);
    let (kinetic, potential) = trolley_and_load(&s, p_t, l.q, theta.q, delta.q);
    let mut parameters = s.table_1(false, true);
    parameters.push(param(
        b,
        0.0,
        "N m s",
        "Sway damping b of D = b (theta'^2 + delta'^2) / 2; b = 2 zeta m_p l^2 sqrt(g / l) \
         gives the damping ratio zeta of the small-angle pendulum",
    ));
    let mut prescribed = ship.declared();
    prescribed.push(Prescribed::new(l, "m", "Rope length l (hoisting)"));
    System {
        name: "crane6".into(),
        doc: "The ship-mounted container crane with the ship in all six motions, hoisting and \
              sway damping: q = (y, theta, delta).\n\nThe ship moves as prescribed: surge x_s, \
              sway y_s, heave z, roll phi, pitch psi, yaw chi, with T_n^s = Trans(x_s, y_s, z) \
              Rot(z, chi) Rot(y, psi) Rot(x, phi) (eq. 5 with the other three motions). The \
              rope length l(t) is prescribed (hoisting), the sway is damped by Rayleigh's \
              D = b (theta'^2 + delta'^2) / 2, and the force f_y drives the trolley along the \
              boom. With x_s = y_s = chi = 0, l constant and b = 0 this is `crane`."
            .into(),
        parameters,
        coordinates: vec![
            coord(y, "m", "Trolley position y along the boom"),
            coord(theta, "rad", "Longitudinal sway angle theta"),
            coord(delta, "rad", "Lateral sway angle delta"),
        ],
        prescribed,
        forces: vec![f_y.symbol, Expr::ZERO, Expr::ZERO],
        inputs: vec![f_y],
        kinetic_energy: kinetic,
        potential_energy: potential,
        dissipation: half() * b * (theta.qd.powi(2) + delta.qd.powi(2)),
        regular: vec![theta.q.cos()],
        notes: Notes {
            excitation: "the ship's motion and the hoisting".into(),
            ..crane_notes(
                "surge x_s, sway y_s, heave z (m), roll phi, pitch psi, yaw chi (rad) and the \
                 rope length l (m)",
            )
        },
        ..Default::default()
    }
}

/// The crane with both drives: the gantry x along the ship's x axis (driven by f_x) and the
/// trolley y along the boom (driven by f_y), the load hanging as in eq. (7); the ship in all
/// six motions, the rope length l(t) prescribed and the sway damped as in `crane6`.
/// q = (x, y, theta, delta). The gantry's moving mass m_g (without the trolley) is at
/// (x, 0, h) in the ship frame, the trolley at (x, y, h).
pub fn crane_gantry() -> System {
    let s = Symbols::new();
    let ship = ShipMotion6::new();
    let l = DynamicSymbol::prescribed("l");
    let b = Expr::parameter("b");
    let m_g = Expr::parameter("m_g");
    let x = DynamicSymbol::coordinate("x");
    let y = DynamicSymbol::coordinate("y");
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    let f_x = Input::new(
        "f_x",
        "N",
        "Force f_x of the gantry drive along the ship's x axis",
    );
    let f_y = trolley_force();
    let t = ship.transform();
    let p_g = trolley_position(&t, x.q, Expr::ZERO, s.h);
    let p_t = trolley_position(&t, x.q, y.q, s.h);
    let (kinetic, potential) = trolley_and_load(&s, p_t, l.q, theta.q, delta.q);
    let v_g = velocity(&p_g);
    let kinetic = kinetic + half() * m_g * speed_squared(&v_g);
    let potential = potential + m_g * s.g * p_g.z;
    let mut parameters = s.table_1(false, false);
    parameters.insert(
        0,
        param(
            m_g,
            40000.0,
            "kg",
            "Moving mass m_g of the gantry (without the trolley)",
        ),
    );
    parameters.push(param(
        b,
        0.0,
        "N m s",
        "Sway damping b of D = b (theta'^2 + delta'^2) / 2; b = 2 zeta m_p l^2 sqrt(g / l) \
         gives the damping ratio zeta of the small-angle pendulum",
    ));
    let mut prescribed = ship.declared();
    prescribed.push(Prescribed::new(l, "m", "Rope length l (hoisting)"));
    System {
        name: "crane_gantry".into(),
        doc: "The ship-mounted container crane with the gantry and the trolley driven: \
              q = (x, y, theta, delta).\n\nThe gantry runs along the ship's x axis (x, driven \
              by f_x), the trolley along the boom (y, driven by f_y); the load hangs at rope \
              length l below the trolley (eq. 7). The ship moves in all six motions as in \
              `crane6`, the rope length is prescribed and the sway damped by \
              D = b (theta'^2 + delta'^2) / 2."
            .into(),
        parameters,
        coordinates: vec![
            coord(x, "m", "Gantry position x along the ship's x axis"),
            coord(y, "m", "Trolley position y along the boom"),
            coord(theta, "rad", "Longitudinal sway angle theta"),
            coord(delta, "rad", "Lateral sway angle delta"),
        ],
        prescribed,
        forces: vec![f_x.symbol, f_y.symbol, Expr::ZERO, Expr::ZERO],
        inputs: vec![f_x, f_y],
        kinetic_energy: kinetic,
        potential_energy: potential,
        dissipation: half() * b * (theta.qd.powi(2) + delta.qd.powi(2)),
        regular: vec![theta.q.cos()],
        notes: Notes {
            excitation: "the ship's motion and the hoisting".into(),
            ..crane_notes(
                "surge x_s, sway y_s, heave z (m), roll phi, pitch psi, yaw chi (rad) and the \
                 rope length l (m)",
            )
        },
        ..Default::default()
    }
}

/// The rope as a chain of `k` rigid links (k >= 1): link j has length l/k, carries the mass
/// m_p/k at its lower end, and hangs at angles (theta_j, delta_j) in the inertial frame;
/// q = (y, theta_1, delta_1, ..., theta_k, delta_k). `chain(1)` is the paper's model.
pub fn chain(k: usize) -> System {
    assert!(k >= 1, "a chain has at least one link");
    let s = Symbols::new();
    let y = DynamicSymbol::coordinate("y");
    let f_y = trolley_force();
    let p_t = trolley_position(&t_ns(&s), s.x, y.q, s.h);
    let kk = Expr::int(k as i64);
    let link_length = s.l / kk;
    let link_mass = s.m_p / kk;
    let v_t = velocity(&p_t);
    let mut kinetic = half() * s.m_t * speed_squared(&v_t);
    let mut potential = s.m_t * s.g * p_t.z;
    let mut coordinates = vec![coord(y, "m", "Trolley position y along the boom")];
    let mut forces = vec![f_y.symbol];
    let mut regular = Vec::new();
    let mut p = p_t;
    for j in 1..=k {
        let theta = DynamicSymbol::coordinate(&format!("theta_{j}"));
        let delta = DynamicSymbol::coordinate(&format!("delta_{j}"));
        p += rope(link_length, theta.q, delta.q);
        kinetic += half() * link_mass * speed_squared(&velocity(&p));
        potential += link_mass * s.g * p.z;
        regular.push(theta.q.cos());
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
        parameters: s.table_1(true, true),
        coordinates,
        prescribed: s.ship(),
        inputs: vec![f_y],
        kinetic_energy: kinetic,
        potential_energy: potential,
        forces,
        regular,
        notes: Notes {
            singular: "a link level with its suspension point (theta_j = +-90 deg)".into(),
            ..crane_notes("heave z (m, up), roll phi (rad, about x), pitch psi (rad, about y)")
        },
        ..Default::default()
    }
}

fn coord(symbol: DynamicSymbol, unit: &str, doc: &str) -> Coordinate {
    Coordinate::new(symbol, unit, doc)
}

/// Every model whose code is checked in under `generated/`.
pub fn all() -> Vec<System> {
    vec![crane(), crane_held(), crane6(), crane_gantry()]
}
