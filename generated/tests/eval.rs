//! The `eval` example, driven in-process through its `run` function.

#[path = "../examples/eval.rs"]
#[allow(dead_code)] // the example's `main`
mod eval;

use crane::Prescribed as ShipMotion;
use harbor_eom::crane;
use nalgebra::{Matrix3, Vector3};
use serde_json::{Value, json};

/// A good input line: Table 1 with a swinging load on a moving ship.
fn good() -> Value {
    json!({
        "m_t": 6000.0, "m_p": 20000.0, "h": 10.0, "l": 8.0, "x": 5.0, "g": 9.81,
        "y": 1.5, "y_d": -0.2, "theta": 0.3, "theta_d": 0.1, "delta": -0.2, "delta_d": 0.05,
        "z": 0.4, "z_d": -0.3, "z_dd": 0.5, "phi": 0.05, "phi_d": 0.02, "phi_dd": -0.01,
        "psi": -0.03, "psi_d": 0.01, "psi_dd": 0.02, "f_y": 1000.0
    })
}

fn with(key: &str, value: Value) -> String {
    let mut v = good();
    v[key] = value;
    v.to_string()
}

fn without(key: &str) -> String {
    let mut v = good();
    v.as_object_mut().unwrap().remove(key);
    v.to_string()
}

/// Runs the example on `lines` joined by newlines; returns stdout lines as JSON, stderr
/// lines, and the count of bad lines.
fn run(lines: &[String]) -> (Vec<Value>, Vec<String>, usize) {
    let input = lines.join("\n") + "\n";
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let bad = eval::run(input.as_bytes(), &mut out, &mut err).unwrap();
    let out = String::from_utf8(out).unwrap();
    let err = String::from_utf8(err).unwrap();
    let out = out
        .lines()
        .map(|l| serde_json::from_str(l).expect("every output line is JSON"))
        .collect();
    (out, err.lines().map(str::to_owned).collect(), bad)
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::from_iterator(v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
}

#[test]
fn a_good_line_is_the_library_answer() {
    let (out, err, bad) = run(&[good().to_string()]);
    assert_eq!((out.len(), err.len(), bad), (1, 0, 0), "{err:?}");
    let o = &out[0];
    let mut keys: Vec<&str> = o.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(keys, ["M", "c", "qdd"]);
    let m = Matrix3::from_row_iterator(
        o["M"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap())),
    );
    let (c, qdd) = (vec3(&o["c"]), vec3(&o["qdd"]));

    // the same numbers as the library, bit for bit (shortest round-trip printing)
    let p = crane::Params::default();
    let q = Vector3::new(1.5, 0.3, -0.2);
    let qd = Vector3::new(-0.2, 0.1, 0.05);
    let s = ShipMotion {
        z: 0.4,
        z_d: -0.3,
        z_dd: 0.5,
        phi: 0.05,
        phi_d: 0.02,
        phi_dd: -0.01,
        psi: -0.03,
        psi_d: 0.01,
        psi_dd: 0.02,
    };
    let u = crane::Inputs { f_y: 1000.0 };
    assert_eq!(m, crane::mass_matrix(&p, &q, &s));
    assert_eq!(c, crane::bias(&p, &q, &qd, &s));
    assert_eq!(qdd, crane::accelerations(&p, &q, &qd, &s, &u).unwrap());
    // convention M qdd + c = f
    let f = Vector3::new(1000.0, 0.0, 0.0);
    assert!((m * qdd + c - f).amax() <= 1e-9 * (m.amax() * qdd.amax() + c.amax()));
}

#[test]
fn bad_lines_are_reported_and_the_next_lines_answered() {
    let lines = vec![
        good().to_string(),
        "{not json".to_owned(),
        without("theta_d"),
        with("l", json!("eight")),
        with("psi", Value::Null),
        String::new(),
        "[1, 2, 3]".to_owned(),
        with("m_p", json!(0.0)),
        good().to_string(),
    ];
    let (out, err, bad) = run(&lines);
    assert_eq!(out.len(), lines.len(), "one output line per input line");
    assert_eq!(bad, 7);
    assert_eq!(err.len(), 7, "{err:?}");
    for i in [0, 8] {
        assert!(out[i].get("qdd").is_some(), "line {}: {}", i + 1, out[i]);
    }
    let expect = [
        (2, None, "invalid JSON"),
        (3, Some("theta_d"), "missing"),
        (4, Some("l"), "not a number"),
        (5, Some("psi"), "not a number"),
        (6, None, "empty line"),
        (7, None, "not a JSON object"),
        (8, Some("m_p"), "singular"),
    ];
    for ((n, key, what), message) in expect.into_iter().zip(&err) {
        let o = &out[n - 1];
        assert_eq!(o["line"], json!(n), "{o}");
        assert_eq!(o["key"], json!(key), "{o}");
        assert!(o["error"].as_str().unwrap().contains(what), "{o}");
        assert!(message.starts_with(&format!("line {n}: ")), "{message}");
        if let Some(key) = key {
            assert!(message.contains(&format!("key `{key}`")), "{message}");
        }
        assert!(message.contains(what), "{message}");
    }
}

#[test]
fn every_missing_key_is_named() {
    for key in eval::KEYS {
        let (out, err, bad) = run(&[without(key)]);
        assert_eq!(bad, 1);
        assert_eq!(out[0]["key"], json!(key));
        assert!(err[0].contains(&format!("key `{key}`")), "{}", err[0]);
    }
}

#[test]
fn out_of_range_numbers_are_errors_not_infinities() {
    // JSON has no infinities; a literal too large for f64 must not slip through as one
    let line = good().to_string().replace("\"z\":0.4", "\"z\":1e999");
    assert!(line.contains("1e999"));
    let (out, err, bad) = run(&[line]);
    assert_eq!(bad, 1);
    assert!(
        out[0]["error"].as_str().unwrap().contains("out of range"),
        "{}",
        out[0]
    );
    assert_eq!(out[0]["key"], json!("z"), "{}", out[0]);
    assert!(err[0].contains("key `z`"), "{}", err[0]);
    // finite inputs whose products overflow are reported, not printed as inf or NaN
    let (out, _, bad) = run(&[with("m_p", json!(1e300)).replace("\"l\":8.0", "\"l\":1e300")]);
    assert_eq!(bad, 1, "{}", out[0]);
}

#[test]
fn vertical_rope_is_singular_and_named() {
    let (out, err, bad) = run(&[with("theta", json!(std::f64::consts::FRAC_PI_2))]);
    assert_eq!(bad, 1, "{}", out[0]);
    assert_eq!(out[0]["key"], json!("theta"));
    assert!(err[0].contains("singular"), "{}", err[0]);
}

#[test]
fn crlf_and_extra_keys_are_accepted() {
    let mut v = good();
    v["comment"] = json!("ignored");
    let input = format!("{v}\r\n{}\r\n", good());
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let bad = eval::run(input.as_bytes(), &mut out, &mut err).unwrap();
    assert_eq!(bad, 0, "{}", String::from_utf8_lossy(&err));
    assert_eq!(String::from_utf8(out).unwrap().lines().count(), 2);
}

#[test]
fn invalid_utf8_is_a_bad_line() {
    let mut input = b"\xff\xfe\n".to_vec();
    input.extend_from_slice(format!("{}\n", good()).as_bytes());
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let bad = eval::run(&input[..], &mut out, &mut err).unwrap();
    assert_eq!(bad, 1);
    let out = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].contains("not UTF-8") && lines[1].contains("qdd"),
        "{out}"
    );
}
