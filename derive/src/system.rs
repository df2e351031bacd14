//! A mechanical system as data: what a model declares and what the emitter consumes.

use crate::expr::Expr;
use crate::lagrange::{DynamicSymbol, EquationsOfMotion, LagrangesMethod, energy_function};

/// A named constant of the model with its default value.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The symbol.
    pub symbol: Expr,
    /// The default value (Table 1 of the paper for the crane).
    pub default: f64,
    /// SI unit, for documentation: `kg`, `m`.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
}

/// A generalized coordinate with its documentation.
#[derive(Clone, Debug)]
pub struct Coordinate {
    /// q, q', q''.
    pub symbol: DynamicSymbol,
    /// SI unit of q.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
}

/// An input (generalized force or control) with its documentation.
#[derive(Clone, Debug)]
pub struct Input {
    /// The symbol.
    pub symbol: Expr,
    /// SI unit.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
}

/// A system described by its energies: everything needed to derive and emit its equations.
#[derive(Clone, Debug)]
pub struct System {
    /// Module name of the generated code, a Rust identifier: `crane`.
    pub name: String,
    /// One-paragraph description, the first line a title.
    pub doc: String,
    /// Constants.
    pub parameters: Vec<Parameter>,
    /// Generalized coordinates q.
    pub coordinates: Vec<Coordinate>,
    /// Prescribed motions s(t) (the ship's heave, roll, pitch).
    pub prescribed: Vec<DynamicSymbol>,
    /// Inputs.
    pub inputs: Vec<Input>,
    /// T(q, q', s, s').
    pub kinetic_energy: Expr,
    /// U(q, s).
    pub potential_energy: Expr,
    /// The generalized force on each coordinate.
    pub forces: Vec<Expr>,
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

    /// Derive `M q'' + c = f` by Lagrange's method.
    pub fn equations_of_motion(&self) -> EquationsOfMotion {
        LagrangesMethod::new(self.lagrangian(), &self.q(), &self.forces).form_lagranges_equations()
    }

    /// The energy function `h = q' . dL/dq' - L`.
    pub fn energy_function(&self) -> Expr {
        energy_function(self.lagrangian(), &self.q())
    }
}
