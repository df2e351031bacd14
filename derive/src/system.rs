//! A mechanical system as data: what a model declares and what the emitter consumes.
//!
//! A [`System`] names its constants, generalized coordinates, prescribed motions and inputs,
//! gives its kinetic and potential energies, and declares what acts on it besides: raw
//! generalized forces, a Rayleigh dissipation function and loads applied at points. Nothing
//! declared is ever dropped: [`System::equations_of_motion`] turns all of it into
//! `M q'' + c = f`, and [`System::check`] refuses, before any derivation, a model that cannot
//! be derived or emitted, naming the model and the symbol.

use nalgebra::Vector3;

use crate::calculus::diff;
use crate::expr::{Expr, Symbol, SymbolKind};
use crate::lagrange::{DynamicSymbol, EquationsOfMotion, LagrangesMethod, energy_function};

/// A named constant of the model with its default value.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The symbol.
    pub symbol: Expr,
    /// The default value.
    pub default: f64,
    /// Unit, for documentation: `kg`, `m`.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

impl Parameter {
    /// A parameter `name` with its default, unit and description.
    pub fn new(name: &str, default: f64, unit: &str, doc: &str) -> Parameter {
        Parameter {
            symbol: Expr::parameter(name),
            default,
            unit: unit.into(),
            doc: doc.into(),
        }
    }
}

/// A generalized coordinate with its documentation.
#[derive(Clone, Debug)]
pub struct Coordinate {
    /// q, q', q''.
    pub symbol: DynamicSymbol,
    /// Unit of q.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

impl Coordinate {
    /// A coordinate with its unit and description.
    pub fn new(symbol: DynamicSymbol, unit: &str, doc: &str) -> Coordinate {
        Coordinate {
            symbol,
            unit: unit.into(),
            doc: doc.into(),
        }
    }
}

/// A prescribed function of time s(t) with its documentation: the emitted struct of prescribed
/// motions carries s, s' and s'' of each.
#[derive(Clone, Debug)]
pub struct Prescribed {
    /// s, s', s''.
    pub symbol: DynamicSymbol,
    /// Unit of s (its rates are per second and per second squared).
    pub unit: String,
    /// What it is.
    pub doc: String,
}

impl Prescribed {
    /// A prescribed motion with its unit and description.
    pub fn new(symbol: DynamicSymbol, unit: &str, doc: &str) -> Prescribed {
        Prescribed {
            symbol,
            unit: unit.into(),
            doc: doc.into(),
        }
    }
}

/// An input (a force or control) with its documentation.
#[derive(Clone, Debug)]
pub struct Input {
    /// The symbol.
    pub symbol: Expr,
    /// Unit.
    pub unit: String,
    /// What it is.
    pub doc: String,
}

impl Input {
    /// An input `name` with its unit and description.
    pub fn new(name: &str, unit: &str, doc: &str) -> Input {
        Input {
            symbol: Expr::input(name),
            unit: unit.into(),
            doc: doc.into(),
        }
    }
}

/// A load applied to the system, turned into generalized forces by virtual work.
#[derive(Clone, Debug)]
pub enum Load {
    /// A force `force` acting at the point `point(q, s)` (both in one inertial frame):
    /// `Q_i = force . d point / d q_i`.
    Force {
        /// Position of the point of application; it may not depend on rates.
        point: Vector3<Expr>,
        /// The force.
        force: Vector3<Expr>,
    },
    /// A torque `torque` acting on a body that turns at `angular_velocity(q, q', s, s')`,
    /// linear in the rates q': `Q_i = torque . d angular_velocity / d q_i'`.
    Torque {
        /// Angular velocity of the body.
        angular_velocity: Vector3<Expr>,
        /// The torque.
        torque: Vector3<Expr>,
    },
}

/// Prose the model gives for the emitted documentation: derive knows mechanics, not the
/// model's domain.
#[derive(Clone, Debug, Default)]
pub struct Notes {
    /// What the prescribed motions are (the doc of their emitted struct).
    pub prescribed: String,
    /// Where the mass matrix is singular, as a phrase: `theta = +-90 deg (the rod level with
    /// its pivot)`. Written into the docs of `accelerations` and into its error.
    pub singular: String,
    /// A sentence added to the doc of the kinetic energy (its source, frame, unit).
    pub kinetic_energy: String,
    /// A sentence added to the doc of the potential energy.
    pub potential_energy: String,
    /// What drives the excitation part of c, as a phrase: `the motion of the base`.
    pub excitation: String,
}

/// A system described by its energies: everything needed to derive and emit its equations.
#[derive(Clone, Debug, Default)]
pub struct System {
    /// Module name of the generated code, a lowercase Rust identifier: `pendulum`.
    pub name: String,
    /// One-paragraph description, the first line a title.
    pub doc: String,
    /// Constants.
    pub parameters: Vec<Parameter>,
    /// Generalized coordinates q.
    pub coordinates: Vec<Coordinate>,
    /// Prescribed motions s(t).
    pub prescribed: Vec<Prescribed>,
    /// Inputs.
    pub inputs: Vec<Input>,
    /// T(q, q', s, s').
    pub kinetic_energy: Expr,
    /// U(q, s).
    pub potential_energy: Expr,
    /// Generalized forces applied directly, one per coordinate (empty: none). They may depend
    /// on the parameters, q, q', the prescribed motions with their rates and accelerations,
    /// and the inputs.
    pub forces: Vec<Expr>,
    /// Rayleigh's dissipation function D(q, q', s, s'): `f_i = -dD/dq_i'`.
    pub dissipation: Expr,
    /// Forces and torques applied at points and bodies.
    pub loads: Vec<Load>,
    /// Functions of q (and the parameters and prescribed motions) that vanish where the
    /// mass matrix is singular, so that a simulator can stop where one changes sign
    /// (`cos(theta)` for a pendulum): the validity conditions of the equations.
    pub regular: Vec<Expr>,
    /// Prose for the emitted documentation.
    pub notes: Notes,
}

/// Why a model cannot be derived or emitted: the model, the symbol when one is at fault, and
/// what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    /// The model's name.
    pub model: String,
    /// The symbol (or the function) at fault, when there is one.
    pub symbol: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.symbol {
            Some(s) => write!(f, "model `{}`, `{s}`: {}", self.model, self.message),
            None => write!(f, "model `{}`: {}", self.model, self.message),
        }
    }
}

impl std::error::Error for ModelError {}

/// Rust's keywords (strict, reserved and the 2018+ ones): no symbol or model may be named so.
const KEYWORDS: [&str; 52] = [
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "union",
];

/// Whether `name` can be a symbol or module of the generated code: lowercase ASCII letters,
/// digits and `_`, starting with a letter, not a keyword.
pub fn valid_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some('a'..='z'))
        && chars.all(|c| matches!(c, 'a'..='z' | '0'..='9' | '_'))
        && !KEYWORDS.contains(&name)
}

/// What a symbol may be in one part of a model: kinds and the highest derivative order of
/// the functions of time.
#[derive(Clone, Copy)]
struct Allowed {
    what: &'static str,
    coordinate_order: Option<u8>,
    prescribed_order: u8,
    inputs: bool,
}

impl System {
    /// The coordinate symbols.
    pub fn q(&self) -> Vec<DynamicSymbol> {
        self.coordinates.iter().map(|c| c.symbol).collect()
    }

    /// `L = T - U`.
    pub fn lagrangian(&self) -> Expr {
        self.kinetic_energy - self.potential_energy
    }

    fn error(&self, symbol: Option<String>, message: String) -> ModelError {
        ModelError {
            model: self.name.clone(),
            symbol,
            message,
        }
    }

    /// Every declared symbol with its identifier (derivatives included), in declaration
    /// order: parameters, coordinates, prescribed motions, inputs.
    pub fn declared(&self) -> Vec<(Expr, String)> {
        let mut out = Vec::new();
        let mut add = |e: Expr| {
            let s = e.as_symbol().expect("declared symbols are symbols");
            out.push((e, s.ident()));
        };
        for p in &self.parameters {
            add(p.symbol);
        }
        for c in &self.coordinates {
            add(c.symbol.q);
            add(c.symbol.qd);
            add(c.symbol.qdd);
        }
        for s in &self.prescribed {
            add(s.symbol.q);
            add(s.symbol.qd);
            add(s.symbol.qdd);
        }
        for i in &self.inputs {
            add(i.symbol);
        }
        out
    }

    /// Checks that the model can be derived and emitted: a valid name, valid and distinct
    /// symbol names, every symbol used declared with the kind it is used as, derivative
    /// orders the method supports, one force per coordinate, and every coordinate carrying
    /// kinetic energy.
    pub fn check(&self) -> Result<(), ModelError> {
        if !valid_identifier(&self.name) {
            return Err(self.error(
                None,
                "the name must be a lowercase Rust identifier (a-z, 0-9, _), not a keyword".into(),
            ));
        }
        if self.coordinates.is_empty() {
            return Err(self.error(None, "no generalized coordinates".into()));
        }
        let kinds: [(&str, Vec<Expr>, SymbolKind); 4] = [
            (
                "parameter",
                self.parameters.iter().map(|p| p.symbol).collect(),
                SymbolKind::Parameter,
            ),
            (
                "coordinate",
                self.coordinates.iter().map(|c| c.symbol.q).collect(),
                SymbolKind::Coordinate,
            ),
            (
                "prescribed motion",
                self.prescribed.iter().map(|s| s.symbol.q).collect(),
                SymbolKind::Prescribed,
            ),
            (
                "input",
                self.inputs.iter().map(|i| i.symbol).collect(),
                SymbolKind::Input,
            ),
        ];
        for (what, symbols, kind) in &kinds {
            for &e in symbols {
                let Some(s) = e.as_symbol() else {
                    return Err(
                        self.error(Some(e.to_string()), format!("a {what} must be a symbol"))
                    );
                };
                if s.kind != *kind || s.order != 0 {
                    return Err(self.error(
                        Some(s.ident()),
                        format!(
                            "declared as a {what} but built as a {:?} of order {}",
                            s.kind, s.order
                        ),
                    ));
                }
                if !valid_identifier(&s.name) {
                    return Err(self.error(
                        Some(s.name.to_string()),
                        "a symbol name must be a lowercase Rust identifier (a-z, 0-9, _), not \
                         a keyword"
                            .into(),
                    ));
                }
            }
        }
        // Identifiers of every symbol and derivative must be distinct: `theta_d` is the rate
        // of `theta` and cannot also be a parameter.
        let declared = self.declared();
        for (i, (e, id)) in declared.iter().enumerate() {
            if let Some((f, _)) = declared[..i].iter().find(|(_, other)| other == id) {
                let (a, b) = (describe(*f), describe(*e));
                return Err(self.error(
                    Some(id.clone()),
                    format!("declared twice: as {a} and as {b}"),
                ));
            }
        }
        if !self.forces.is_empty() && self.forces.len() != self.coordinates.len() {
            return Err(self.error(
                None,
                format!(
                    "{} generalized forces for {} coordinates: give one per coordinate (or none)",
                    self.forces.len(),
                    self.coordinates.len()
                ),
            ));
        }
        let energy = Allowed {
            what: "the kinetic energy",
            coordinate_order: Some(1),
            prescribed_order: 1,
            inputs: false,
        };
        self.check_uses(self.kinetic_energy, energy)?;
        self.check_uses(
            self.potential_energy,
            Allowed {
                what: "the potential energy",
                coordinate_order: Some(0),
                ..energy
            },
        )?;
        let force = Allowed {
            what: "a generalized force",
            coordinate_order: Some(1),
            prescribed_order: 2,
            inputs: true,
        };
        for &f in &self.forces {
            self.check_uses(f, force)?;
        }
        self.check_uses(
            self.dissipation,
            Allowed {
                what: "the dissipation function",
                ..energy
            },
        )?;
        for &g in &self.regular {
            self.check_uses(
                g,
                Allowed {
                    what: "a regularity condition",
                    coordinate_order: Some(0),
                    prescribed_order: 0,
                    inputs: false,
                },
            )?;
        }
        for load in &self.loads {
            let (place, value, place_allowed) = match load {
                Load::Force { point, force } => (
                    point,
                    force,
                    Allowed {
                        what: "the point of a force",
                        coordinate_order: Some(0),
                        prescribed_order: 0,
                        inputs: false,
                    },
                ),
                Load::Torque {
                    angular_velocity,
                    torque,
                } => (
                    angular_velocity,
                    torque,
                    Allowed {
                        what: "the angular velocity of a torque",
                        ..energy
                    },
                ),
            };
            for k in 0..3 {
                self.check_uses(place[k], place_allowed)?;
                self.check_uses(
                    value[k],
                    Allowed {
                        what: "an applied force or torque",
                        ..force
                    },
                )?;
            }
        }
        // Every coordinate carries kinetic energy, or its row of M vanishes.
        for c in &self.coordinates {
            let in_t = self.kinetic_energy.contains(c.symbol.qd);
            if !in_t {
                let anywhere = self.kinetic_energy.contains(c.symbol.q)
                    || self.potential_energy.contains(c.symbol.q);
                let message = if anywhere {
                    format!(
                        "its rate {} appears nowhere in the kinetic energy: the mass matrix \
                         would be singular",
                        c.symbol.qd
                    )
                } else {
                    "the coordinate appears in no energy".to_string()
                };
                return Err(self.error(Some(c.symbol.name()), message));
            }
        }
        Ok(())
    }

    /// Every symbol of `e` is declared, with the kind and order it is used as.
    fn check_uses(&self, e: Expr, allowed: Allowed) -> Result<(), ModelError> {
        for sym in e.free_symbols() {
            let s = sym.as_symbol().expect("free symbols are symbols");
            let base = Expr::symbol(&s.name, s.kind);
            let declared = match s.kind {
                SymbolKind::Parameter => self.parameters.iter().any(|p| p.symbol == base),
                SymbolKind::Coordinate => self.coordinates.iter().any(|c| c.symbol.q == base),
                SymbolKind::Prescribed => self.prescribed.iter().any(|p| p.symbol.q == base),
                SymbolKind::Input => self.inputs.iter().any(|i| i.symbol == base),
            };
            if !declared {
                let other = self.declared().into_iter().find(|(d, _)| {
                    d.as_symbol()
                        .is_some_and(|d| d.name == s.name && d.order == 0)
                });
                let message = match other {
                    Some((d, _)) => format!(
                        "{} uses it as a {}, but it is declared as {}",
                        allowed.what,
                        kind_name(s.kind),
                        describe(d)
                    ),
                    None => format!(
                        "{} uses it, but the model declares no {} of that name",
                        allowed.what,
                        kind_name(s.kind)
                    ),
                };
                return Err(self.error(Some(s.ident()), message));
            }
            let too_high = match s.kind {
                SymbolKind::Coordinate => allowed.coordinate_order.is_none_or(|o| s.order > o),
                SymbolKind::Prescribed => s.order > allowed.prescribed_order,
                SymbolKind::Input => !allowed.inputs,
                SymbolKind::Parameter => false,
            };
            if too_high {
                return Err(self.error(
                    Some(s.ident()),
                    format!("{} may not depend on {}", allowed.what, order_name(&s)),
                ));
            }
        }
        Ok(())
    }

    /// The generalized forces of everything the model declares besides its energies: the
    /// raw forces, `-dD/dq'` of the dissipation function, and the virtual work of the loads.
    pub fn forcing_parts(&self) -> ForcingParts {
        let n = self.coordinates.len();
        let mut applied: Vec<Expr> = if self.forces.is_empty() {
            vec![Expr::ZERO; n]
        } else {
            self.forces.clone()
        };
        for load in &self.loads {
            for (i, c) in self.coordinates.iter().enumerate() {
                let q = match load {
                    Load::Force { point, force } => {
                        (0..3).map(|k| force[k] * diff(point[k], c.symbol.q)).sum()
                    }
                    Load::Torque {
                        angular_velocity,
                        torque,
                    } => (0..3)
                        .map(|k| torque[k] * diff(angular_velocity[k], c.symbol.qd))
                        .sum(),
                };
                applied[i] += q;
            }
        }
        let dissipation = self
            .coordinates
            .iter()
            .map(|c| crate::simplify(-diff(self.dissipation, c.symbol.qd)))
            .collect();
        ForcingParts {
            applied: applied.into_iter().map(crate::simplify).collect(),
            dissipation,
        }
    }

    /// Derive `M q'' + c = f` by Lagrange's method, after [`System::check`].
    pub fn equations_of_motion(&self) -> Result<EquationsOfMotion, ModelError> {
        self.check()?;
        self.guarded("the equations of motion", || self.derive_checked())
    }

    /// Runs `step` of the engine on this model and turns a panic of the engine into an error
    /// naming the model and the step: an expression that simplifies to zero used as a divisor
    /// (`1 / (sin^2 x + cos^2 x - 1)`), or a coefficient beyond 128 bits (a power of a sum in
    /// the hundreds). The engine's message says which; the default panic hook has printed it
    /// with its place already. A model that cannot be derived fails at generation, loudly.
    pub(crate) fn guarded<T>(
        &self,
        step: &str,
        f: impl FnOnce() -> Result<T, ModelError>,
    ) -> Result<T, ModelError> {
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
            Ok(result) => result,
            Err(payload) => {
                let why = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "the engine stopped".into());
                Err(self.error(
                    Some(step.into()),
                    format!("cannot be derived as written: {why}"),
                ))
            }
        }
    }

    fn derive_checked(&self) -> Result<EquationsOfMotion, ModelError> {
        let parts = self.forcing_parts();
        let forcing: Vec<Expr> = parts
            .applied
            .iter()
            .zip(&parts.dissipation)
            .map(|(&a, &d)| crate::simplify(a + d))
            .collect();
        let mut eom = LagrangesMethod::new(self.lagrangian(), &self.q(), &forcing)
            .form_lagranges_equations()
            .map_err(|m| self.error(None, m))?;
        // T quadratic in the rates gives M(q, s): anything else is not a mass matrix.
        for (i, row) in eom.mass_matrix.iter().enumerate() {
            for (j, m) in row.iter().enumerate() {
                let moving = m.free_symbols().into_iter().find(|e| {
                    e.as_symbol()
                        .is_some_and(|s| s.order > 0 || s.kind == SymbolKind::Input)
                });
                if let Some(e) = moving {
                    return Err(self.error(
                        Some(e.as_symbol().expect("a symbol").ident()),
                        format!(
                            "M{}{} depends on it: the kinetic energy must be a quadratic form \
                             in the rates (of the coordinates and prescribed motions)",
                            i + 1,
                            j + 1
                        ),
                    ));
                }
            }
        }
        for (i, c) in self.coordinates.iter().enumerate() {
            if eom.mass_matrix[i][i].is_zero() {
                return Err(self.error(
                    Some(c.symbol.name()),
                    format!(
                        "M{}{} is identically zero: the kinetic energy does not depend on its rate",
                        i + 1,
                        i + 1
                    ),
                ));
            }
        }
        eom.forcing_parts = parts;
        Ok(eom)
    }

    /// The energy function `h = q' . dL/dq' - L`.
    pub fn energy_function(&self) -> Expr {
        energy_function(self.lagrangian(), &self.q())
    }
}

/// The generalized forces in their parts; they add up to [`EquationsOfMotion::forcing`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ForcingParts {
    /// Raw generalized forces and the virtual work of the loads.
    pub applied: Vec<Expr>,
    /// `-dD/dq_i'` of the dissipation function.
    pub dissipation: Vec<Expr>,
}

fn kind_name(k: SymbolKind) -> &'static str {
    match k {
        SymbolKind::Parameter => "parameter",
        SymbolKind::Coordinate => "coordinate",
        SymbolKind::Prescribed => "prescribed motion",
        SymbolKind::Input => "input",
    }
}

fn order_name(s: &Symbol) -> String {
    match (s.kind, s.order) {
        (SymbolKind::Input, _) => format!("the input {}", s.name),
        (_, 0) => format!("the {} {}", kind_name(s.kind), s.name),
        (_, 1) => format!("the rate {} of {}", s.ident(), s.name),
        (_, _) => format!("the acceleration {} of {}", s.ident(), s.name),
    }
}

/// `the coordinate theta`, `the rate theta_d of theta`.
fn describe(e: Expr) -> String {
    order_name(&e.as_symbol().expect("symbol"))
}
