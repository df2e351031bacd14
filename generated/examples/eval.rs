//! Evaluates the free-trolley crane equations `M qdd + c = f`, q = (y, theta, delta), for
//! states read from standard input, one JSON object per line:
//!
//! ```text
//! cargo run --release -p harbor-eom --example eval < states.jsonl
//! ```
//!
//! Every input line must carry the keys of [`KEYS`] as JSON numbers (SI units, radians):
//! the parameters `m_t m_p h l x g`, the state `y y_d theta theta_d delta delta_d`, the ship
//! motion `z z_d z_dd phi phi_d phi_dd psi psi_d psi_dd` and the trolley force `f_y`. Other
//! keys are ignored.
//!
//! Every input line gets exactly one output line on standard output, so that output line `n`
//! answers input line `n`:
//!
//! * `{"M":[[..3..],[..3..],[..3..]],"c":[..3..],"qdd":[..3..]}` for a good line, where `qdd`
//!   solves `M qdd = f - c` with `f = (f_y, 0, 0)`; numbers are printed in the shortest form
//!   that reads back to the same `f64`;
//! * `{"error":"..","key":"theta","line":7}` for a line that cannot be evaluated (not JSON,
//!   not an object, a key missing, a value that is not a finite number, a singular mass
//!   matrix, an overflowing result); `key` is `null` when no single key is at fault (bad
//!   JSON, an empty line), but a number too large for `f64` (`1e999`) names its key. The same message goes to standard error as
//!   `line 7: key `theta`: ...`, and the next lines are still answered.
//!
//! The exit status is 0 when every line was evaluated, 1 when some line was not, and 2 when
//! reading or writing failed.

use crane::Prescribed as ShipMotion;
use harbor_eom::{EomError, crane};
use nalgebra::Vector3;
use serde_json::{Map, Value, json};
use std::io::{self, BufRead, Write};
use std::process::ExitCode;

/// The keys every input line must carry, in the order they are checked.
pub const KEYS: [&str; 22] = [
    "m_t", "m_p", "h", "l", "x", "g", "y", "y_d", "theta", "theta_d", "delta", "delta_d", "z",
    "z_d", "z_dd", "phi", "phi_d", "phi_dd", "psi", "psi_d", "psi_dd", "f_y",
];

/// Why one line could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct LineError {
    /// The key at fault, if a single one is.
    pub key: Option<&'static str>,
    /// What is wrong, without the line number.
    pub message: String,
}

impl LineError {
    fn new(key: Option<&'static str>, message: impl Into<String>) -> LineError {
        LineError {
            key,
            message: message.into(),
        }
    }
}

/// The answer to one good line.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    pub m: nalgebra::Matrix3<f64>,
    pub c: Vector3<f64>,
    pub qdd: Vector3<f64>,
}

impl Evaluation {
    /// The output object `{"M": .., "c": .., "qdd": ..}`.
    pub fn to_json(&self) -> Value {
        let row = |i: usize| json!([self.m[(i, 0)], self.m[(i, 1)], self.m[(i, 2)]]);
        json!({
            "M": [row(0), row(1), row(2)],
            "c": [self.c[0], self.c[1], self.c[2]],
            "qdd": [self.qdd[0], self.qdd[1], self.qdd[2]],
        })
    }
}

fn number(object: &Map<String, Value>, key: &'static str) -> Result<f64, LineError> {
    let value = object
        .get(key)
        .ok_or_else(|| LineError::new(Some(key), "missing"))?;
    let x = value
        .as_f64()
        .ok_or_else(|| LineError::new(Some(key), format!("not a number: {value}")))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(LineError::new(Some(key), format!("not finite: {x}")))
    }
}

/// Evaluates one input line.
pub fn evaluate(line: &str) -> Result<Evaluation, LineError> {
    if line.trim().is_empty() {
        return Err(LineError::new(None, "empty line"));
    }
    let value: Value = serde_json::from_str(line).map_err(|e| {
        // a literal beyond f64 (1e999, the only way to write an infinity in JSON): name the
        // key it belongs to, the last one that starts before the error's column
        let key = if e.to_string().starts_with("number out of range") {
            let before = line.get(..e.column().min(line.len())).unwrap_or(line);
            KEYS.iter()
                .filter_map(|k| before.rfind(&format!("\"{k}\"")).map(|at| (at, *k)))
                .max()
                .map(|(_, k)| k)
        } else {
            None
        };
        LineError::new(key, format!("invalid JSON: {e}"))
    })?;
    let object = value
        .as_object()
        .ok_or_else(|| LineError::new(None, "not a JSON object"))?;
    let mut v = [0.0; KEYS.len()];
    for (slot, key) in v.iter_mut().zip(KEYS) {
        *slot = number(object, key)?;
    }
    let [
        m_t,
        m_p,
        h,
        l,
        x,
        g,
        y,
        y_d,
        theta,
        theta_d,
        delta,
        delta_d,
        z,
        z_d,
        z_dd,
        phi,
        phi_d,
        phi_dd,
        psi,
        psi_d,
        psi_dd,
        f_y,
    ] = v;
    let p = crane::Params {
        m_t,
        m_p,
        h,
        l,
        x,
        g,
    };
    let q = Vector3::new(y, theta, delta);
    let q_d = Vector3::new(y_d, theta_d, delta_d);
    let s = ShipMotion {
        z,
        z_d,
        z_dd,
        phi,
        phi_d,
        phi_dd,
        psi,
        psi_d,
        psi_dd,
    };
    let u = crane::Inputs { f_y };
    let m = crane::mass_matrix(&p, &q, &s);
    let c = crane::bias(&p, &q, &q_d, &s);
    if !(m.iter().all(|e| e.is_finite()) && c.iter().all(|e| e.is_finite())) {
        return Err(LineError::new(
            None,
            "M or c overflows: inputs too large for f64",
        ));
    }
    let qdd = crane::accelerations(&p, &q, &q_d, &s, &u).map_err(|e| match e {
        EomError::NonFinite { name, .. } => {
            // `number` rejects non-finite inputs first; keep the library's name if not
            let key = KEYS.iter().copied().find(|k| *k == name);
            LineError::new(key, e.to_string())
        }
        EomError::SingularMassMatrix { .. } => {
            // a non-positive mass or length, or else the rope at theta = +-90 deg
            let key = [("m_t", m_t), ("m_p", m_p), ("l", l)]
                .into_iter()
                .find(|(_, v)| *v <= 0.0)
                .map_or("theta", |(k, _)| k);
            LineError::new(Some(key), e.to_string())
        }
        other => LineError::new(None, other.to_string()),
    })?;
    Ok(Evaluation { m, c, qdd })
}

/// The output line for one input line: the evaluation, or the error object.
pub fn answer(line_number: usize, line: &str) -> (Value, Option<LineError>) {
    match evaluate(line) {
        Ok(e) => (e.to_json(), None),
        Err(e) => (
            json!({ "error": e.message, "key": e.key, "line": line_number }),
            Some(e),
        ),
    }
}

/// Answers every line of `input` on `output` (one line each), reports bad lines on `errors`,
/// and returns how many lines were bad.
pub fn run(
    input: impl BufRead,
    output: &mut impl Write,
    errors: &mut impl Write,
) -> io::Result<usize> {
    let mut bad = 0;
    for (i, bytes) in input.split(b'\n').enumerate() {
        let bytes = bytes?;
        let n = i + 1;
        let (value, error) = match std::str::from_utf8(&bytes) {
            Ok(text) => answer(n, text.strip_suffix('\r').unwrap_or(text)),
            Err(_) => {
                let e = LineError::new(None, "not UTF-8");
                (
                    json!({ "error": e.message, "key": null, "line": n }),
                    Some(e),
                )
            }
        };
        writeln!(output, "{value}")?;
        if let Some(e) = error {
            bad += 1;
            match e.key {
                Some(key) => writeln!(errors, "line {n}: key `{key}`: {}", e.message)?,
                None => writeln!(errors, "line {n}: {}", e.message)?,
            }
        }
    }
    output.flush()?;
    Ok(bad)
}

fn main() -> ExitCode {
    let stdin = io::stdin();
    let mut stdout = io::stdout().lock();
    let mut stderr = io::stderr().lock();
    match run(stdin.lock(), &mut stdout, &mut stderr) {
        Ok(0) => ExitCode::SUCCESS,
        Ok(_) => ExitCode::from(1),
        Err(e) => {
            let _ = writeln!(stderr, "eval: {e}");
            ExitCode::from(2)
        }
    }
}
