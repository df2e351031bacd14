//! Lagrange's method: from the energies to `M(q, s) q'' + c(q, q', s, s', s'') = f`.

use crate::calculus::{diff, dt, subs};
use crate::expr::{Expr, SymbolKind};
use crate::rational::Rational;
use crate::trig::simplify;

/// A generalized coordinate q(t) with its rate and acceleration: SymPy's `dynamicsymbols`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DynamicSymbol {
    /// q
    pub q: Expr,
    /// q'
    pub qd: Expr,
    /// q''
    pub qdd: Expr,
}

impl DynamicSymbol {
    fn of_kind(name: &str, kind: SymbolKind) -> DynamicSymbol {
        DynamicSymbol {
            q: Expr::symbol_of_order(name, kind, 0),
            qd: Expr::symbol_of_order(name, kind, 1),
            qdd: Expr::symbol_of_order(name, kind, 2),
        }
    }

    /// A generalized coordinate.
    pub fn coordinate(name: &str) -> DynamicSymbol {
        DynamicSymbol::of_kind(name, SymbolKind::Coordinate)
    }

    /// A prescribed function of time (a ship motion), with its first two derivatives.
    pub fn prescribed(name: &str) -> DynamicSymbol {
        DynamicSymbol::of_kind(name, SymbolKind::Prescribed)
    }

    /// The name.
    pub fn name(&self) -> String {
        self.q.as_symbol().expect("symbol").name.to_string()
    }
}

/// The parts of the bias vector `c`, each a column over the coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct BiasParts {
    /// Terms quadratic in the generalized velocities (Coriolis and centrifugal), ship still.
    pub coriolis: Vec<Expr>,
    /// `c` at `q' = 0` with the ship still: the weight in the ship's tilted frame.
    pub gravity: Vec<Expr>,
    /// Every term containing a rate or acceleration of a prescribed motion: it vanishes when
    /// the ship is still.
    pub ship_excitation: Vec<Expr>,
}

/// The equations of motion `M q'' + c = f` in normal form.
#[derive(Clone, Debug, PartialEq)]
pub struct EquationsOfMotion {
    /// The coordinates, in order.
    pub coordinates: Vec<DynamicSymbol>,
    /// Row i, column j: the coefficient of `q_j''` in the Euler-Lagrange expression of `q_i`.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `c_i`: the Euler-Lagrange expression of `q_i` at `q'' = 0`.
    pub bias: Vec<Expr>,
    /// `c` split into its parts; they add up to `bias` exactly.
    pub parts: BiasParts,
    /// The generalized forces `f`.
    pub forcing: Vec<Expr>,
}

/// Lagrange's method for a system with prescribed motions (the ship): the Lagrangian may
/// depend on time explicitly through prescribed symbols, which [`dt`] differentiates.
pub struct LagrangesMethod {
    lagrangian: Expr,
    coordinates: Vec<DynamicSymbol>,
    forces: Vec<Expr>,
}

impl LagrangesMethod {
    /// `L = T - U`, the coordinates, and the generalized force on each coordinate.
    pub fn new(lagrangian: Expr, coordinates: &[DynamicSymbol], forces: &[Expr]) -> Self {
        assert_eq!(
            coordinates.len(),
            forces.len(),
            "one generalized force per coordinate"
        );
        LagrangesMethod {
            lagrangian,
            coordinates: coordinates.to_vec(),
            forces: forces.to_vec(),
        }
    }

    /// The Euler-Lagrange expression of each coordinate, `d/dt(dL/dq_i') - dL/dq_i`, in
    /// trigonometric normal form.
    pub fn euler_lagrange(&self) -> Vec<Expr> {
        let l = simplify(self.lagrangian);
        self.coordinates
            .iter()
            .map(|c| {
                let momentum = simplify(diff(l, c.qd));
                let term1 = dt(momentum);
                let term2 = diff(l, c.q);
                simplify(term1 - term2)
            })
            .collect()
    }

    /// Form the equations `M q'' + c = f`. Rows are not divided or rescaled.
    pub fn form_lagranges_equations(&self) -> EquationsOfMotion {
        let el = self.euler_lagrange();
        let accel_zero: Vec<(Expr, Expr)> = self
            .coordinates
            .iter()
            .map(|c| (c.qdd, Expr::ZERO))
            .collect();
        let mass_matrix = el
            .iter()
            .map(|&row| {
                self.coordinates
                    .iter()
                    .map(|c| simplify(diff(row, c.qdd)))
                    .collect()
            })
            .collect();
        let bias: Vec<Expr> = el
            .iter()
            .map(|&row| simplify(subs(row, &accel_zero)))
            .collect();
        let mut parts = BiasParts {
            coriolis: Vec::new(),
            gravity: Vec::new(),
            ship_excitation: Vec::new(),
        };
        for &ci in &bias {
            let (mut cor, mut grav, mut ship) = (Vec::new(), Vec::new(), Vec::new());
            for (t, c) in ci.terms() {
                let syms = t.free_symbols();
                let has = |pred: &dyn Fn(SymbolKind, u8) -> bool| {
                    syms.iter().any(|s| {
                        let s = s.as_symbol().expect("symbol");
                        pred(s.kind, s.order)
                    })
                };
                if has(&|k, o| k == SymbolKind::Prescribed && o > 0) {
                    ship.push((t, c));
                } else if has(&|k, o| k == SymbolKind::Coordinate && o > 0) {
                    cor.push((t, c));
                } else {
                    grav.push((t, c));
                }
            }
            parts.coriolis.push(Expr::sum_of(cor));
            parts.gravity.push(Expr::sum_of(grav));
            parts.ship_excitation.push(Expr::sum_of(ship));
        }
        EquationsOfMotion {
            coordinates: self.coordinates.clone(),
            mass_matrix,
            bias,
            parts,
            forcing: self.forces.clone(),
        }
    }
}

/// `q' . dL/dq' - L`: the energy function (Jacobi integral), in normal form.
pub fn energy_function(lagrangian: Expr, coordinates: &[DynamicSymbol]) -> Expr {
    let l = simplify(lagrangian);
    let mut h = -l;
    for c in coordinates {
        h += c.qd * diff(l, c.qd);
    }
    simplify(h)
}

/// `1/2`, handy for kinetic energies.
pub fn half() -> Expr {
    Expr::num(Rational::new(1, 2))
}
