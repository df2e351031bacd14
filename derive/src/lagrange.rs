//! Lagrange's method: from the energies to `M(q, s) q'' + c(q, q', s, s', s'') = f`.

use crate::calculus::{diff, dt};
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

    /// A prescribed function of time, with its first two derivatives.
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
    /// Terms with a generalized velocity and no rate or acceleration of a prescribed motion
    /// (Coriolis and centrifugal terms).
    pub coriolis: Vec<Expr>,
    /// `c` at `q' = 0` with the prescribed motions still: the forces of the potential.
    pub gravity: Vec<Expr>,
    /// Every term containing a rate or acceleration of a prescribed motion: it vanishes when
    /// the prescribed motions stand still.
    pub excitation: Vec<Expr>,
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
    /// The generalized forces `f`, in normal form.
    pub forcing: Vec<Expr>,
    /// `f` in its parts (set by [`crate::System::equations_of_motion`]; empty otherwise).
    pub forcing_parts: crate::system::ForcingParts,
}

/// Lagrange's method for a system with prescribed motions: the Lagrangian may depend on time
/// explicitly through prescribed symbols, which [`dt`] differentiates.
pub struct LagrangesMethod {
    lagrangian: Expr,
    coordinates: Vec<DynamicSymbol>,
    forces: Vec<Expr>,
}

impl LagrangesMethod {
    /// `L = T - U`, the coordinates, and the generalized force on each coordinate (an empty
    /// slice: no forces).
    pub fn new(lagrangian: Expr, coordinates: &[DynamicSymbol], forces: &[Expr]) -> Self {
        let forces = if forces.is_empty() {
            vec![Expr::ZERO; coordinates.len()]
        } else {
            forces.to_vec()
        };
        LagrangesMethod {
            lagrangian,
            coordinates: coordinates.to_vec(),
            forces,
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

    /// Form the equations `M q'' + c = f`. Rows are not divided or rescaled. An error says
    /// why the Euler-Lagrange expressions are not of that form (forces and coordinates of
    /// different counts, a row not linear in the accelerations).
    pub fn form_lagranges_equations(&self) -> Result<EquationsOfMotion, String> {
        let n = self.coordinates.len();
        if self.forces.len() != n {
            return Err(format!(
                "{} generalized forces for {n} coordinates",
                self.forces.len()
            ));
        }
        let el = self.euler_lagrange();
        // Each row is linear in the accelerations: split its terms (in normal form) by the
        // acceleration they carry. M_ij collects the terms with q_j'' (divided by it), c_i the
        // terms with none. Sub-sums of a normal form, divided by an atom they all contain, are
        // themselves in normal form, so no further simplification is needed.
        let mut mass_matrix = vec![vec![Expr::ZERO; n]; n];
        let mut bias = Vec::with_capacity(n);
        for (i, &row) in el.iter().enumerate() {
            let mut m_terms: Vec<Vec<(Expr, Rational)>> = vec![Vec::new(); n];
            let mut c_terms = Vec::new();
            for (t, c) in row.terms() {
                let factors = if t.is_one() { Vec::new() } else { t.factors() };
                let hits: Vec<usize> = (0..n)
                    .filter(|&j| factors.iter().any(|(b, _)| *b == self.coordinates[j].qdd))
                    .collect();
                match hits.as_slice() {
                    [] => c_terms.push((t, c)),
                    [j] => {
                        let rest: Vec<(Expr, i32)> = factors
                            .iter()
                            .filter(|(b, _)| *b != self.coordinates[*j].qdd)
                            .copied()
                            .collect();
                        let x = factors
                            .iter()
                            .find(|(b, _)| *b == self.coordinates[*j].qdd)
                            .map(|f| f.1);
                        if x != Some(1) {
                            return Err(format!(
                                "row {} is not linear in the accelerations: a term has {}",
                                i + 1,
                                t
                            ));
                        }
                        m_terms[*j].push((Expr::product_of(rest), c));
                    }
                    _ => {
                        return Err(format!("row {} has a product of accelerations: {t}", i + 1));
                    }
                }
            }
            for (j, terms) in m_terms.into_iter().enumerate() {
                mass_matrix[i][j] = Expr::sum_of(terms);
            }
            bias.push(Expr::sum_of(c_terms));
        }
        let mut parts = BiasParts {
            coriolis: Vec::new(),
            gravity: Vec::new(),
            excitation: Vec::new(),
        };
        for &ci in &bias {
            let (mut cor, mut grav, mut exc) = (Vec::new(), Vec::new(), Vec::new());
            for (t, c) in ci.terms() {
                let syms = t.free_symbols();
                let has = |pred: &dyn Fn(SymbolKind, u8) -> bool| {
                    syms.iter().any(|s| {
                        let s = s.as_symbol().expect("symbol");
                        pred(s.kind, s.order)
                    })
                };
                if has(&|k, o| k == SymbolKind::Prescribed && o > 0) {
                    exc.push((t, c));
                } else if has(&|k, o| k == SymbolKind::Coordinate && o > 0) {
                    cor.push((t, c));
                } else {
                    grav.push((t, c));
                }
            }
            parts.coriolis.push(Expr::sum_of(cor));
            parts.gravity.push(Expr::sum_of(grav));
            parts.excitation.push(Expr::sum_of(exc));
        }
        Ok(EquationsOfMotion {
            coordinates: self.coordinates.clone(),
            mass_matrix,
            bias,
            parts,
            forcing: self.forces.iter().map(|&f| simplify(f)).collect(),
            forcing_parts: Default::default(),
        })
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

/// The partial derivatives of the residual `r = M q'' + c - f` that a linearization needs,
/// each entry in normal form: those of `c - f` with respect to q, q', the prescribed motions
/// (values, rates, accelerations) and the inputs, and those of M with respect to q and the
/// prescribed values (M depends on nothing else). With q'' from `M q'' = f - c`,
/// `dr/dz = d(c - f)/dz + (dM/dz) q''` for every variable z.
#[derive(Clone, Debug, PartialEq)]
pub struct ResidualJacobians {
    /// `[i][j]`: d(c_i - f_i)/dq_j.
    pub q: Vec<Vec<Expr>>,
    /// `[i][j]`: d(c_i - f_i)/dq_j'.
    pub q_d: Vec<Vec<Expr>>,
    /// `[order][i][k]`: d(c_i - f_i)/d(s_k, s_k', s_k'').
    pub s: [Vec<Vec<Expr>>; 3],
    /// `[i][k]`: d(c_i - f_i)/du_k.
    pub u: Vec<Vec<Expr>>,
    /// `[k][i][j]`: dM_ij/dq_k.
    pub m_q: Vec<Vec<Vec<Expr>>>,
    /// `[k][i][j]`: dM_ij/ds_k.
    pub m_s: Vec<Vec<Vec<Expr>>>,
}

impl EquationsOfMotion {
    /// The partial derivatives of the residual for a system with prescribed motions
    /// `prescribed` and inputs `inputs` (see [`ResidualJacobians`]).
    pub fn jacobians(&self, prescribed: &[DynamicSymbol], inputs: &[Expr]) -> ResidualJacobians {
        let r: Vec<Expr> = self
            .bias
            .iter()
            .zip(&self.forcing)
            .map(|(&c, &f)| c - f)
            .collect();
        let by = |vars: &[Expr]| -> Vec<Vec<Expr>> {
            r.iter()
                .map(|&ri| vars.iter().map(|&v| simplify(diff(ri, v))).collect())
                .collect()
        };
        let q: Vec<Expr> = self.coordinates.iter().map(|c| c.q).collect();
        let q_d: Vec<Expr> = self.coordinates.iter().map(|c| c.qd).collect();
        let s0: Vec<Expr> = prescribed.iter().map(|s| s.q).collect();
        let s1: Vec<Expr> = prescribed.iter().map(|s| s.qd).collect();
        let s2: Vec<Expr> = prescribed.iter().map(|s| s.qdd).collect();
        let of_m = |v: Expr| -> Vec<Vec<Expr>> {
            self.mass_matrix
                .iter()
                .map(|row| row.iter().map(|&m| simplify(diff(m, v))).collect())
                .collect()
        };
        ResidualJacobians {
            q: by(&q),
            q_d: by(&q_d),
            s: [by(&s0), by(&s1), by(&s2)],
            u: by(inputs),
            m_q: q.iter().map(|&v| of_m(v)).collect(),
            m_s: s0.iter().map(|&v| of_m(v)).collect(),
        }
    }
}
