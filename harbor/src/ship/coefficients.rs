//! RAOs from WAMIT's hydrodynamic coefficients, the files open panel codes (Capytaine, HAMS,
//! NEMOH) also write: `PREFIX.1` (added mass and radiation damping), `PREFIX.3` (excitation),
//! `PREFIX.hst` (hydrostatic and gravitational restoring) and `PREFIX.frc` (mass matrix and
//! external damping and stiffness), with the scales from `PREFIX.out` (or `PREFIX.gdf`).
//!
//! The motions solve, per period and heading, the 6 x 6 complex system
//! [-w^2 (M + A) + i w (B + B_ext) + C + C_ext] xi = X, WAMIT's equations of motion for the
//! time factor e^{i w t}, about the body origin.
//!
//! Non-dimensional forms (WAMIT manual, output definitions; L = ULEN, r(i) = 1 for the
//! rotational modes 4-6, 0 for the translations 1-3):
//! - `.1`: `PER I J A_bar B_bar`, A_ij = rho L^(3 + r(i) + r(j)) A_bar,
//!   B_ij = rho w L^(3 + r(i) + r(j)) B_bar. PER = -1 is the zero-frequency limit, PER = 0 the
//!   infinite-frequency one (those rows have no B). Pairs not listed are zero (WAMIT leaves out
//!   the pairs that vanish by symmetry); every mode's diagonal must be there at every period.
//! - `.3`: `PER BETA I |X| phase Re Im`, X_i = rho g L^(2 + r(i)) X_bar per metre of wave
//!   amplitude.
//! - `.hst`: `I J C_bar`, C_ij = rho g L^(2 + r(i) + r(j)) C_bar, all 36 pairs; it holds the
//!   gravitational terms too (C_44 = rho g (I_wp + V z_b) - m g z_g), with the centre of
//!   gravity of the `.frc`.
//! - `.frc`, alternative form 2 (IALTFRC = 2): header, IOPTN, RHO, XCG YCG ZCG, IMASS and the
//!   6 x 6 mass matrix about the origin, IDAMP and the external damping, ISTIF and the
//!   external stiffness, NBETAH and its headings, NFIELD and its points. Dimensional (SI).
//!   Alternative form 1 (VCG and the radii of gyration XPRDCT) is refused.
//! - `.out`: `Gravity:`, `Length scale:` and `Water density:` of WAMIT's log; without it the
//!   second line of the `.gdf` (`ULEN GRAV`).
//!
//! PER is the period in seconds: a `PREFIX.cfg` that sets IPERIO (or IPEROUT) to anything else
//! is refused.

// Index loops over (i, j) mirror the matrix formulas.
#![allow(clippy::needless_range_loop)]

use super::rao::{Grid, parse_grid};
use super::{MODE_IS_ROTATION, MODE_NAMES, RaoTable, WamitError, solve6};
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

type Mat6 = [[f64; 6]; 6];
/// The line each (i, j) entry came from (0: not given).
type Seen = [[usize; 6]; 6];

/// WAMIT's hydrodynamic coefficients of one rigid body, dimensional (SI: kg, kg m, kg m^2,
/// N s/m ..., N/m, N m/rad; excitation per metre of wave amplitude), about the body origin.
#[derive(Clone, Debug, PartialEq)]
pub struct WamitCoefficients {
    /// The prefix the files were read from, for reports.
    pub name: String,
    /// Water density (kg/m^3), from the `.frc`.
    pub rho: f64,
    /// Acceleration of gravity (m/s^2) and WAMIT's length scale ULEN (m).
    pub gravity: f64,
    pub ulen: f64,
    /// Frequencies (rad/s), ascending, and the periods (s) as written in the files.
    pub omega: Vec<f64>,
    pub period: Vec<f64>,
    /// Added mass and radiation damping at each frequency.
    pub added_mass: Vec<Mat6>,
    pub damping: Vec<Mat6>,
    /// Added mass in the zero- and infinite-frequency limits (PER = -1 and 0), when given.
    pub added_mass_zero_frequency: Option<Mat6>,
    pub added_mass_infinite_frequency: Option<Mat6>,
    /// Headings (deg), ascending, 0 to 180.
    pub heading: Vec<f64>,
    /// excitation[h * omega.len() + w][i]: force (N/m) or moment (N m/m) of mode i + 1.
    pub excitation: Vec<[Complex64; 6]>,
    /// Hydrostatic and gravitational restoring.
    pub restoring: Mat6,
    /// Mass matrix about the origin, external damping and external stiffness (`.frc`).
    pub mass: Mat6,
    pub external_damping: Mat6,
    pub external_stiffness: Mat6,
    /// Centre of gravity (m) of the `.frc`.
    pub centre_of_gravity: [f64; 3],
}

/// `prefix` with `.ext` appended (the prefix may itself contain dots).
fn with_ext(prefix: &Path, ext: &str) -> PathBuf {
    let mut s = OsString::from(prefix.as_os_str());
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn read(path: &Path) -> Result<String, WamitError> {
    std::fs::read_to_string(path).map_err(|e| WamitError {
        file: path.display().to_string(),
        line: 0,
        message: format!("cannot read the file: {e}"),
    })
}

/// Non-blank lines of a file with their 1-based numbers, and number parsing that names the
/// file, the line and the column.
struct Reader<'a> {
    file: String,
    lines: Vec<(usize, Vec<&'a str>)>,
    next: usize,
}

impl<'a> Reader<'a> {
    fn new(text: &'a str, file: &str) -> Self {
        let lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(i, l)| (i + 1, l.split_whitespace().collect()))
            .collect();
        Reader {
            file: file.to_string(),
            lines,
            next: 0,
        }
    }

    fn err(&self, line: usize, message: String) -> WamitError {
        WamitError {
            file: self.file.clone(),
            line,
            message,
        }
    }

    /// The line number of the last non-blank line (0 for an empty file).
    fn last_line(&self) -> usize {
        self.lines.last().map_or(0, |l| l.0)
    }

    /// The next non-blank line, or an error saying the file ends before `what`.
    fn line(&mut self, what: &str) -> Result<(usize, Vec<&'a str>), WamitError> {
        let Some(l) = self.lines.get(self.next).cloned() else {
            return Err(self.err(
                self.last_line(),
                format!("the file ends here, before {what} (truncated?)"),
            ));
        };
        self.next += 1;
        Ok(l)
    }

    fn num(&self, ln: usize, fields: &[&str], k: usize, what: &str) -> Result<f64, WamitError> {
        let f = fields
            .get(k)
            .ok_or_else(|| self.err(ln, format!("column {} ({what}) is missing", k + 1)))?;
        let v: f64 = f.parse().map_err(|_| {
            self.err(
                ln,
                format!("column {} ({what}) `{f}` is not a number", k + 1),
            )
        })?;
        if !v.is_finite() {
            return Err(self.err(ln, format!("column {} ({what}) is not finite", k + 1)));
        }
        Ok(v)
    }

    fn int(&self, ln: usize, fields: &[&str], k: usize, what: &str) -> Result<i64, WamitError> {
        let f = fields
            .get(k)
            .ok_or_else(|| self.err(ln, format!("column {} ({what}) is missing", k + 1)))?;
        f.parse().map_err(|_| {
            self.err(
                ln,
                format!("column {} ({what}) `{f}` is not an integer", k + 1),
            )
        })
    }

    /// A mode number 1..6 in column k.
    fn mode(&self, ln: usize, fields: &[&str], k: usize, what: &str) -> Result<usize, WamitError> {
        let i = self.int(ln, fields, k, what)?;
        if !(1..=6).contains(&i) {
            return Err(self.err(
                ln,
                format!(
                    "mode {i} in column {} ({what}): only the six rigid-body modes 1..6 of \
                     one body are read",
                    k + 1
                ),
            ));
        }
        Ok(i as usize - 1)
    }

    fn columns(
        &self,
        ln: usize,
        fields: &[&str],
        n: &[usize],
        layout: &str,
    ) -> Result<(), WamitError> {
        if n.contains(&fields.len()) {
            Ok(())
        } else {
            Err(self.err(
                ln,
                format!("expected {layout}, found {} columns", fields.len()),
            ))
        }
    }
}

/// The exponent k of ULEN in the dimensional form of a coefficient of modes (i, j):
/// `base` + the number of rotational modes among them.
fn ulen_power(base: i32, modes: &[usize]) -> i32 {
    base + modes.iter().filter(|&&m| MODE_IS_ROTATION[m]).count() as i32
}

/// The `.1` file: added mass and damping per positive period (non-dimensional, keyed by the
/// period's bits), the two limits, and the first line of each period.
struct RadiationFile {
    periods: BTreeMap<u64, (f64, usize, Mat6, Mat6)>,
    zero: Option<Mat6>,
    infinite: Option<Mat6>,
}

fn parse_radiation(text: &str, file: &str) -> Result<RadiationFile, WamitError> {
    let mut r = Reader::new(text, file);
    if r.lines.is_empty() {
        return Err(r.err(
            0,
            "no data lines (a .1 file of added mass and damping was expected)".into(),
        ));
    }
    // (period bits) -> (period, first line, A, B, lines); the limits: (A, lines, first line).
    type Block = (f64, usize, Mat6, Mat6, Seen);
    type Limit = (Mat6, Seen, usize);
    let mut blocks: BTreeMap<u64, Block> = BTreeMap::new();
    let mut limits: [Option<Limit>; 2] = [None, None];
    while r.next < r.lines.len() {
        let (ln, f) = r.line("a data line")?;
        let per = r.num(ln, &f, 0, "period PER")?;
        let limit = if per == -1.0 {
            Some(0)
        } else if per == 0.0 {
            Some(1)
        } else if per > 0.0 {
            None
        } else {
            return Err(r.err(
                ln,
                format!(
                    "period {per}: a .1 file has positive periods, or -1 (zero frequency) \
                     and 0 (infinite frequency)"
                ),
            ));
        };
        let i = r.mode(ln, &f, 1, "mode I")?;
        let j = r.mode(ln, &f, 2, "mode J")?;
        let a = match limit {
            Some(_) => {
                r.columns(
                    ln,
                    &f,
                    &[4, 5],
                    "4 columns `PER I J A_bar` for PER = -1 or 0",
                )?;
                r.num(ln, &f, 3, "added mass A_bar")?
            }
            None => {
                r.columns(ln, &f, &[5], "5 columns `PER I J A_bar B_bar`")?;
                r.num(ln, &f, 3, "added mass A_bar")?
            }
        };
        let seen = match limit {
            Some(k) => {
                let e = limits[k].get_or_insert(([[0.0; 6]; 6], [[0; 6]; 6], ln));
                e.0[i][j] = a;
                &mut e.1
            }
            None => {
                let b = r.num(ln, &f, 4, "damping B_bar")?;
                let e = blocks.entry(per.to_bits()).or_insert((
                    per,
                    ln,
                    [[0.0; 6]; 6],
                    [[0.0; 6]; 6],
                    [[0; 6]; 6],
                ));
                e.2[i][j] = a;
                e.3[i][j] = b;
                &mut e.4
            }
        };
        if seen[i][j] != 0 {
            return Err(r.err(
                ln,
                format!(
                    "duplicate entry for period {per}, modes ({}, {}) (first on line {})",
                    i + 1,
                    j + 1,
                    seen[i][j]
                ),
            ));
        }
        seen[i][j] = ln;
    }
    let missing_diagonal = |seen: &Seen| (0..6).find(|&m| seen[m][m] == 0);
    for (per, first, _, _, seen) in blocks.values() {
        if let Some(m) = missing_diagonal(seen) {
            return Err(r.err(
                *first,
                format!(
                    "period {per} s (from this line) has no added mass and damping of mode {} \
                     ({}, pair ({}, {})): every mode's diagonal is needed",
                    m + 1,
                    MODE_NAMES[m],
                    m + 1,
                    m + 1
                ),
            ));
        }
    }
    for (k, name) in [
        (0, "zero-frequency (PER = -1)"),
        (1, "infinite-frequency (PER = 0)"),
    ] {
        if let Some((_, seen, first)) = &limits[k]
            && let Some(m) = missing_diagonal(seen)
        {
            return Err(r.err(
                *first,
                format!(
                    "the {name} added mass (from this line) has no mode {} ({}, pair ({}, {}))",
                    m + 1,
                    MODE_NAMES[m],
                    m + 1,
                    m + 1
                ),
            ));
        }
    }
    if blocks.len() < 2 {
        return Err(r.err(
            0,
            format!(
                "{} positive period(s): at least two are needed",
                blocks.len()
            ),
        ));
    }
    let [zero, infinite] = limits.map(|l| l.map(|x| x.0));
    Ok(RadiationFile {
        periods: blocks
            .into_iter()
            .map(|(k, (per, ln, a, b, _))| (k, (per, ln, a, b)))
            .collect(),
        zero,
        infinite,
    })
}

fn parse_restoring(text: &str, file: &str) -> Result<Mat6, WamitError> {
    let mut r = Reader::new(text, file);
    let mut c = [[0.0; 6]; 6];
    let mut seen: Seen = [[0; 6]; 6];
    if r.lines.is_empty() {
        return Err(r.err(
            0,
            "no data lines (a .hst file of restoring coefficients was expected)".into(),
        ));
    }
    while r.next < r.lines.len() {
        let (ln, f) = r.line("a data line")?;
        r.columns(ln, &f, &[3], "3 columns `I J C_bar`")?;
        let i = r.mode(ln, &f, 0, "mode I")?;
        let j = r.mode(ln, &f, 1, "mode J")?;
        let v = r.num(ln, &f, 2, "restoring C_bar")?;
        if seen[i][j] != 0 {
            return Err(r.err(
                ln,
                format!(
                    "duplicate entry for modes ({}, {}) (first on line {})",
                    i + 1,
                    j + 1,
                    seen[i][j]
                ),
            ));
        }
        seen[i][j] = ln;
        c[i][j] = v;
    }
    for i in 0..6 {
        for j in 0..6 {
            if seen[i][j] == 0 {
                return Err(r.err(
                    r.last_line(),
                    format!(
                        "no entry for modes ({}, {}): a .hst file lists all 36 pairs (the data \
                         end on this line)",
                        i + 1,
                        j + 1
                    ),
                ));
            }
        }
    }
    if c[2][2] <= 0.0 {
        return Err(r.err(
            seen[2][2],
            format!(
                "heave restoring C(3,3) = {}: a floating body has a positive waterplane area",
                c[2][2]
            ),
        ));
    }
    Ok(c)
}

/// What the `.frc` gives.
struct ForceControl {
    rho: f64,
    rho_line: usize,
    cg: [f64; 3],
    mass: Mat6,
    damping: Mat6,
    stiffness: Mat6,
}

fn parse_force_control(text: &str, file: &str) -> Result<ForceControl, WamitError> {
    let mut r = Reader::new(text, file);
    if r.lines.is_empty() {
        return Err(r.err(
            0,
            "empty file (a .frc force control file was expected)".into(),
        ));
    }
    // The header is free text; it is skipped whatever it holds.
    r.line("the header line")?;
    let (ln, f) = r.line("the IOPTN line")?;
    if f.is_empty() || f.len() > 9 {
        return Err(r.err(
            ln,
            format!(
                "expected the IOPTN line (1 to 9 integers), found {} columns",
                f.len()
            ),
        ));
    }
    for k in 0..f.len() {
        r.int(ln, &f, k, "IOPTN")?;
    }
    let (ln, f) = r.line("RHO (alternative form 2) or VCG (form 1)")?;
    r.columns(ln, &f, &[1], "one number: RHO (alternative form 2)")?;
    let rho = r.num(ln, &f, 0, "RHO")?;
    let rho_line = ln;
    let (ln, f) = r.line("XCG YCG ZCG")?;
    r.columns(ln, &f, &[3], "3 numbers `XCG YCG ZCG`")?;
    let cg = [
        r.num(ln, &f, 0, "XCG")?,
        r.num(ln, &f, 1, "YCG")?,
        r.num(ln, &f, 2, "ZCG")?,
    ];
    let (ln, f) = r.line("IMASS")?;
    if f.len() == 3 {
        return Err(r.err(
            ln,
            "this is alternative form 1 of the .frc (VCG, then the radii of gyration XPRDCT, \
             3 x 3): not supported; give the 6 x 6 mass matrix about the origin in \
             alternative form 2 (RHO, XCG YCG ZCG, IMASS = 1 and the matrix; IALTFRC = 2)"
                .into(),
        ));
    }
    r.columns(ln, &f, &[1], "one integer IMASS (alternative form 2)")?;
    if !(rho > 500.0 && rho < 2000.0) {
        return Err(r.err(
            rho_line,
            format!(
                "RHO = {rho} kg/m^3 is not a water density (alternative form 2 gives RHO here)"
            ),
        ));
    }
    let Some((mass, mass_line)) = flagged_matrix(&mut r, (ln, f), "IMASS", "mass matrix")? else {
        return Err(r.err(
            ln,
            "IMASS = 0: no mass matrix; the motions need the body's 6 x 6 mass matrix (IMASS = 1)"
                .into(),
        ));
    };
    let l = r.line("IDAMP")?;
    let damping = flagged_matrix(&mut r, l, "IDAMP", "external damping matrix")?
        .map_or([[0.0; 6]; 6], |m| m.0);
    let l = r.line("ISTIF")?;
    let stiffness = flagged_matrix(&mut r, l, "ISTIF", "external stiffness matrix")?
        .map_or([[0.0; 6]; 6], |m| m.0);
    let (ln, f) = r.line("NBETAH")?;
    let nbetah = r.int(ln, &f, 0, "NBETAH")?;
    if nbetah < 0 {
        return Err(r.err(ln, format!("NBETAH = {nbetah} is negative")));
    }
    if nbetah > 0 {
        let (l, g) = r.line("the NBETAH headings")?;
        for k in 0..nbetah as usize {
            r.num(l, &g, k, "BETAH")?;
        }
    }
    let (ln, f) = r.line("NFIELD")?;
    let nfield = r.int(ln, &f, 0, "NFIELD")?;
    if nfield < 0 {
        return Err(r.err(ln, format!("NFIELD = {nfield} is negative")));
    }
    for k in 0..nfield {
        let (l, g) = r.line(&format!("field point {}", k + 1))?;
        r.columns(l, &g, &[3], "3 coordinates of a field point")?;
    }
    if let Some((l, _)) = r.lines.get(r.next) {
        return Err(r.err(*l, "unexpected data after the field points (NFIELD)".into()));
    }
    check_mass_matrix(&mass, cg).map_err(|m| r.err(mass_line, m))?;
    Ok(ForceControl {
        rho,
        rho_line,
        cg,
        mass,
        damping,
        stiffness,
    })
}

/// A flag line (`flag` = 0: no matrix, 1: the 6 x 6 `what` follows on six lines); the matrix
/// and the flag's line.
fn flagged_matrix(
    r: &mut Reader,
    (ln, f): (usize, Vec<&str>),
    flag: &str,
    what: &str,
) -> Result<Option<(Mat6, usize)>, WamitError> {
    r.columns(ln, &f, &[1], &format!("one integer {flag}"))?;
    match r.int(ln, &f, 0, flag)? {
        0 => Ok(None),
        1 => {
            let mut m = [[0.0; 6]; 6];
            for (i, row) in m.iter_mut().enumerate() {
                let (l, g) = r.line(&format!("row {} of the {what}", i + 1))?;
                r.columns(
                    l,
                    &g,
                    &[6],
                    &format!("6 numbers, row {} of the {what}", i + 1),
                )?;
                for (j, v) in row.iter_mut().enumerate() {
                    *v = r.num(l, &g, j, what)?;
                }
            }
            Ok(Some((m, ln)))
        }
        k => Err(r.err(
            ln,
            format!("{flag} = {k}: expected 0 (no matrix) or 1 (a 6 x 6 matrix follows)"),
        )),
    }
}

/// The rigid-body mass matrix about the origin has the structure m [[I, -S(r_g)], [S(r_g),
/// J]] (S the cross-product matrix): equal masses on the diagonal, symmetric, the couplings
/// those of the centre of gravity of the `.frc` (M_15 = m z_g, M_24 = -m z_g, ...). A matrix
/// about the centre of gravity (no couplings while z_g != 0) fails this.
fn check_mass_matrix(m: &Mat6, cg: [f64; 3]) -> Result<(), String> {
    let mass = m[0][0];
    // The entries are finite (checked when read).
    if mass <= 0.0 || m[1][1] != mass || m[2][2] != mass {
        return Err(format!(
            "mass matrix (from the next line): M(1,1), M(2,2), M(3,3) = {}, {}, {} must be \
             one positive mass",
            m[0][0], m[1][1], m[2][2]
        ));
    }
    let scale = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 0..6 {
        for j in 0..i {
            if (m[i][j] - m[j][i]).abs() > 1e-9 * scale {
                return Err(format!(
                    "mass matrix (from the next line) is not symmetric: M({},{}) = {} but \
                     M({},{}) = {}",
                    i + 1,
                    j + 1,
                    m[i][j],
                    j + 1,
                    i + 1,
                    m[j][i]
                ));
            }
        }
        if i >= 3 && m[i][i] <= 0.0 {
            return Err(format!(
                "mass matrix: M({0},{0}) = {1} must be positive",
                i + 1,
                m[i][i]
            ));
        }
    }
    let [xg, yg, zg] = cg;
    let want = [
        (0, 4, mass * zg),
        (0, 5, -mass * yg),
        (1, 3, -mass * zg),
        (1, 5, mass * xg),
        (2, 3, mass * yg),
        (2, 4, -mass * xg),
        (0, 3, 0.0),
        (1, 4, 0.0),
        (2, 5, 0.0),
        (0, 1, 0.0),
        (0, 2, 0.0),
        (1, 2, 0.0),
    ];
    let tol = 1e-6 * mass * (1.0 + xg.abs().max(yg.abs()).max(zg.abs()));
    for (i, j, v) in want {
        if (m[i][j] - v).abs() > tol {
            return Err(format!(
                "mass matrix: M({},{}) = {} but the centre of gravity ({xg}, {yg}, {zg}) m of \
                 the XCG line gives {v}: WAMIT's mass matrix is about the body origin, not the \
                 centre of gravity",
                i + 1,
                j + 1,
                m[i][j]
            ));
        }
    }
    Ok(())
}

/// Gravity, ULEN and (when the `.out` says) the water density.
struct Scales {
    gravity: f64,
    ulen: f64,
    rho: Option<(f64, String)>,
}

/// From WAMIT's log: ` Gravity:     9.81000                Length scale:        1.00000` and
/// ` Water depth:        infinite       Water density:     1025.00000`.
fn scales_from_out(text: &str, file: &str) -> Result<Scales, WamitError> {
    let err = |line: usize, message: String| WamitError {
        file: file.to_string(),
        line,
        message,
    };
    let value_after = |line: &str, key: &str| -> Option<String> {
        let k = line.find(key)?;
        line[k + key.len()..]
            .split_whitespace()
            .next()
            .map(str::to_string)
    };
    let (mut gravity, mut ulen, mut rho) = (None, None, None);
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        for (key, slot) in [
            ("Gravity:", &mut gravity),
            ("Length scale:", &mut ulen),
            ("Water density:", &mut rho),
        ] {
            if slot.is_none()
                && let Some(v) = value_after(line, key)
            {
                let x: f64 = v
                    .parse()
                    .map_err(|_| err(ln, format!("`{key}` is followed by `{v}`, not a number")))?;
                if !(x.is_finite() && x > 0.0) {
                    return Err(err(ln, format!("`{key}` {x} must be positive")));
                }
                *slot = Some((x, ln));
            }
        }
    }
    let (Some(g), Some(l)) = (gravity, ulen) else {
        return Err(err(
            0,
            "no `Gravity:` and `Length scale:` lines (a WAMIT .out log was expected)".into(),
        ));
    };
    Ok(Scales {
        gravity: g.0,
        ulen: l.0,
        rho: rho.map(|r| (r.0, format!("{file}:{}", r.1))),
    })
}

/// From the second line of a `.gdf`: `ULEN GRAV`.
fn scales_from_gdf(text: &str, file: &str) -> Result<Scales, WamitError> {
    let mut r = Reader::new(text, file);
    r.line("the header line")?;
    let (ln, f) = r.line("the `ULEN GRAV` line")?;
    let ulen = r.num(ln, &f, 0, "ULEN")?;
    let gravity = r.num(ln, &f, 1, "GRAV")?;
    if !(ulen > 0.0 && gravity > 0.0) {
        return Err(r.err(
            ln,
            format!("ULEN = {ulen}, GRAV = {gravity}: both must be positive"),
        ));
    }
    Ok(Scales {
        gravity,
        ulen,
        rho: None,
    })
}

/// Refuses a `.cfg` that makes PER something other than the period, or names another form
/// of the `.frc` than alternative form 2.
fn check_cfg(text: &str, file: &str) -> Result<(), WamitError> {
    for (i, line) in text.lines().enumerate() {
        let Some((key, value)) = line.split_once('=') else {
            continue;
        };
        let key = key.trim().to_ascii_uppercase();
        let value = value.split_whitespace().next().unwrap_or("");
        let bad = |message: String| WamitError {
            file: file.to_string(),
            line: i + 1,
            message,
        };
        match key.as_str() {
            "IPERIO" | "IPEROUT" if value != "1" => {
                return Err(bad(format!(
                    "{key} = {value}: the PER column is then not the period in seconds, which \
                     is all this reader takes (IPERIO = 1)"
                )));
            }
            "IALTFRC" if value != "2" => {
                return Err(bad(format!(
                    "IALTFRC = {value}: only alternative form 2 of the .frc (the 6 x 6 mass \
                     matrix) is read"
                )));
            }
            _ => {}
        }
    }
    Ok(())
}

/// In a long wave the heave force per metre of amplitude tends to the hydrostatic force less
/// the inertia of the water the hull displaces and entrains, X_3 -> C_33 - w^2 (M_33 + A_33)
/// (with M_33 = rho V for a floating body). Where the longest period's wave is long against
/// the waterplane (k sqrt(A_wp) < 0.05) and far from heave resonance (that estimate above
/// C_33 / 2), |X_3| must lie within 0.8 and 1.25 times it at every heading. Catches a `.3` and
/// a `.hst` or `.frc` that do not belong together, a `.4` in place of a `.3`, a wrong ULEN.
fn check_long_wave_heave_force(
    c: &WamitCoefficients,
    exc: &Grid,
    file3: &str,
) -> Result<(), WamitError> {
    let w = 0; // ascending frequencies: the longest period
    let om = c.omega[w];
    let k = om * om / c.gravity;
    let c33 = c.restoring[2][2];
    let awp = c33 / (c.rho * c.gravity);
    let expected = c33 - om * om * (c.mass[2][2] + c.added_mass[w][2][2]);
    if k * awp.sqrt() >= 0.05 || expected < 0.5 * c33 {
        return Ok(());
    }
    let nw = c.omega.len();
    for (h, beta) in c.heading.iter().enumerate() {
        let x3 = c.excitation[h * nw + w][2].norm();
        let ratio = x3 / expected;
        if !(0.8..=1.25).contains(&ratio) {
            return Err(WamitError {
                file: file3.to_string(),
                line: exc.lines[2][h * nw + w],
                message: format!(
                    "heave excitation |X_3| = {x3:.6e} N/m at the longest period {} s, heading \
                     {beta} deg, is {ratio:.4} times C_33 - w^2 (M_33 + A_33) = {expected:.6e} \
                     N/m of the .hst, .frc and .1: in so long a wave the two should agree \
                     (files of different bodies, a wrong ULEN, or not an excitation file?)",
                    c.period[w]
                ),
            });
        }
    }
    Ok(())
}

impl WamitCoefficients {
    /// Reads `PREFIX.1`, `.3`, `.hst`, `.frc` and `.out` (or `.gdf`), checking `PREFIX.cfg`
    /// when it is there.
    pub fn read(prefix: &Path) -> Result<Self, WamitError> {
        let path = |ext: &str| with_ext(prefix, ext);
        let name = |ext: &str| path(ext).display().to_string();
        let cfg = path("cfg");
        if cfg.exists() {
            check_cfg(&read(&cfg)?, &name("cfg"))?;
        }
        let scales = if path("out").exists() {
            scales_from_out(&read(&path("out"))?, &name("out"))?
        } else if path("gdf").exists() {
            scales_from_gdf(&read(&path("gdf"))?, &name("gdf"))?
        } else {
            return Err(WamitError {
                file: name("out"),
                line: 0,
                message: format!(
                    "neither this WAMIT log nor {} is there: one of them is needed for the \
                     gravity and the length scale ULEN that make the coefficients dimensional",
                    name("gdf")
                ),
            });
        };
        let frc = parse_force_control(&read(&path("frc"))?, &name("frc"))?;
        if let Some((rho, at)) = &scales.rho
            && (rho / frc.rho - 1.0).abs() > 1e-6
        {
            return Err(WamitError {
                file: name("frc"),
                line: frc.rho_line,
                message: format!("RHO = {} kg/m^3 but {at} says {rho}", frc.rho),
            });
        }
        let rad = parse_radiation(&read(&path("1"))?, &name("1"))?;
        let exc: Grid = parse_grid(&read(&path("3"))?, &name("3"), "a .3 excitation file")?;
        let hst = parse_restoring(&read(&path("hst"))?, &name("hst"))?;
        let (rho, g, l) = (frc.rho, scales.gravity, scales.ulen);
        // Periods: the same in .1 and .3.
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
        let nw = exc.omega.len();
        for (w, &per) in exc.period.iter().enumerate() {
            if !rad.periods.values().any(|p| same(p.0, per)) {
                return Err(WamitError {
                    file: name("3"),
                    line: exc.lines[0][w],
                    message: format!("period {per} s is not in {}", name("1")),
                });
            }
        }
        for (per, ln, _, _) in rad.periods.values() {
            if !exc.period.iter().any(|&p| same(p, *per)) {
                return Err(WamitError {
                    file: name("1"),
                    line: *ln,
                    message: format!("period {per} s has no excitation in {}", name("3")),
                });
            }
        }
        let dim = |base: i32, modes: &[usize]| l.powi(ulen_power(base, modes));
        let mut added_mass = Vec::with_capacity(nw);
        let mut damping = Vec::with_capacity(nw);
        for (&per, &w) in exc.period.iter().zip(&exc.omega) {
            let (_, _, a, b) = rad
                .periods
                .values()
                .find(|p| same(p.0, per))
                .expect("periods checked above");
            added_mass.push(std::array::from_fn(|i| {
                std::array::from_fn(|j| rho * dim(3, &[i, j]) * a[i][j])
            }));
            damping.push(std::array::from_fn(|i| {
                std::array::from_fn(|j| rho * w * dim(3, &[i, j]) * b[i][j])
            }));
        }
        let limit = |m: Option<Mat6>| {
            m.map(|a| {
                std::array::from_fn(|i| std::array::from_fn(|j| rho * dim(3, &[i, j]) * a[i][j]))
            })
        };
        let nh = exc.heading.len();
        let excitation = (0..nh * nw)
            .map(|k| std::array::from_fn(|i| exc.values[i][k] * (rho * g * dim(2, &[i]))))
            .collect();
        let restoring =
            std::array::from_fn(|i| std::array::from_fn(|j| rho * g * dim(2, &[i, j]) * hst[i][j]));
        let c = WamitCoefficients {
            name: prefix.display().to_string(),
            rho,
            gravity: g,
            ulen: l,
            omega: exc.omega.clone(),
            period: exc.period.clone(),
            added_mass,
            damping,
            added_mass_zero_frequency: limit(rad.zero),
            added_mass_infinite_frequency: limit(rad.infinite),
            heading: exc.heading.clone(),
            excitation,
            restoring,
            mass: frc.mass,
            external_damping: frc.damping,
            external_stiffness: frc.stiffness,
            centre_of_gravity: frc.cg,
        };
        check_long_wave_heave_force(&c, &exc, &name("3"))?;
        Ok(c)
    }

    /// The motion RAOs (m/m, rad/m) at frequency index `w` and heading index `h`: the solution
    /// of [-w^2 (M + A) + i w (B + B_ext) + C + C_ext] xi = X.
    pub fn solve(&self, w: usize, h: usize) -> Option<[Complex64; 6]> {
        let om = self.omega[w];
        let (a, b) = (&self.added_mass[w], &self.damping[w]);
        let z = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                Complex64::new(
                    -om * om * (self.mass[i][j] + a[i][j])
                        + self.restoring[i][j]
                        + self.external_stiffness[i][j],
                    om * (b[i][j] + self.external_damping[i][j]),
                )
            })
        });
        solve6(z, self.excitation[h * self.omega.len() + w])
    }

    /// The RAO table of the motions on the grid of the `.3`, interpolated like a `.4` file's.
    pub fn rao_table(&self) -> Result<RaoTable, WamitError> {
        let nw = self.omega.len();
        let mut values: [Vec<Complex64>; 6] =
            std::array::from_fn(|_| Vec::with_capacity(nw * self.heading.len()));
        for h in 0..self.heading.len() {
            for w in 0..nw {
                let xi = self.solve(w, h).ok_or_else(|| WamitError {
                    file: self.name.clone(),
                    line: 0,
                    message: format!(
                        "the equations of motion are singular at period {} s, heading {} deg",
                        self.period[w], self.heading[h]
                    ),
                })?;
                for (m, v) in values.iter_mut().enumerate() {
                    v.push(xi[m]);
                }
            }
        }
        let table = RaoTable::from_grid(
            format!("WAMIT coefficients {}", self.name),
            self.omega.clone(),
            self.heading.clone(),
            values,
        );
        table
            .check_motion_magnitudes()
            .map_err(|(_, message)| WamitError {
                file: self.name.clone(),
                line: 0,
                message: format!("the RAOs solved from the coefficients: {message}"),
            })?;
        Ok(table)
    }
}

impl RaoTable {
    /// The RAOs solved from WAMIT's hydrodynamic coefficients `PREFIX.1`, `.3`, `.hst`, `.frc`
    /// (and `.out` or `.gdf` for the scales); see [`WamitCoefficients`].
    pub fn from_coefficients(prefix: &Path) -> Result<RaoTable, WamitError> {
        WamitCoefficients::read(prefix)?.rao_table()
    }
}
