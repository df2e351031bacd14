//! Scatter diagrams: the shipped IACS Rec. 34 table against the sums printed in the
//! standard, the CSV format, and every kind of bad table named by line and column.

use harbor::linear::{Cells, LinearError, PeriodKind, ScatterDiagram};
use proptest::prelude::*;

fn parse(text: &str) -> Result<ScatterDiagram, LinearError> {
    ScatterDiagram::parse(text, "t.csv")
}

fn err(text: &str) -> String {
    parse(text).unwrap_err().to_string()
}

/// The shipped North Atlantic table: 17 Hs classes (0.5 to 16.5 m) by 18 Tz classes (1.5 to
/// 18.5 s); the row sums that the standard prints for the first four rows (3050, 22575, 23810,
/// 19128) and its grand total of 100,000 agree with the cells to their rounding.
#[test]
fn iacs_rec34_against_its_printed_sums() {
    let d = ScatterDiagram::iacs_rec34_north_atlantic().unwrap();
    assert_eq!(d.period_kind, PeriodKind::Tz);
    assert_eq!(d.cells, Cells::Counts);
    let hs: Vec<f64> = (0..17).map(|i| 0.5 + i as f64).collect();
    let tz: Vec<f64> = (0..18).map(|i| 1.5 + i as f64).collect();
    assert_eq!(d.hs, hs);
    assert_eq!(d.periods, tz);
    assert!((d.total - 100_000.0).abs() < 0.5, "total {}", d.total);
    for (i, printed) in [3050.0, 22575.0, 23810.0, 19128.0].into_iter().enumerate() {
        let row: f64 = d.probability[i].iter().sum::<f64>() * d.total;
        assert!(
            (row - printed).abs() < 0.5,
            "row Hs {}: {row} vs {printed}",
            d.hs[i]
        );
    }
    let p: f64 = d.probability.iter().flatten().sum();
    assert!((p - 1.0).abs() < 1e-12);
    // The most frequent sea state: Hs 2.5 m, Tz 8.5 s, 7449.5 per 100,000.
    assert!((d.probability[2][7] * d.total - 7449.5).abs() < 1e-9);
    assert_eq!(d.occupied_cells(), 197);
}

/// Comments, blank lines, CRLF, a byte-order mark, spaces and the case of the header are
/// accepted; counts are normalized by their total; a probability table within the tolerance
/// is divided by its sum.
#[test]
fn the_format() {
    let text = "\u{feff}# a comment\r\n\r\nTZ Counts, 6, 8\r\n 1.0 , 10, 20\r\n3.0,30,40\r\n";
    let d = parse(text).unwrap();
    assert_eq!(
        (d.hs.clone(), d.periods.clone()),
        (vec![1.0, 3.0], vec![6.0, 8.0])
    );
    assert_eq!(d.probability, vec![vec![0.1, 0.2], vec![0.3, 0.4]]);
    assert_eq!(d.total, 100.0);
    let d = parse("tp, 6\n1, 5\n").unwrap();
    assert_eq!((d.period_kind, d.cells), (PeriodKind::Tp, Cells::Counts));
    let d = parse("t1 probability, 6, 7\n1, 0.5, 0.5004\n").unwrap();
    assert_eq!(
        (d.period_kind, d.cells),
        (PeriodKind::T1, Cells::Probability)
    );
    assert!((d.probability[0].iter().sum::<f64>() - 1.0).abs() < 1e-15);
}

/// Every kind of bad table is an error naming the line and column.
#[test]
fn bad_tables_are_named() {
    let cases = [
        ("", "the table is empty"),
        ("# only a comment\n\n", "the table is empty"),
        ("tz, 6, 7\n", "no Hs rows"),
        ("tz\n1\n", "no period classes"),
        (
            "hs, 6, 7\n1, 1, 2\n",
            "line 1, column 1: `hs`: expected the period kind",
        ),
        ("tz weights, 6\n1, 1\n", "line 1, column 1: `tz weights`"),
        ("tz counts extra, 6\n1, 1\n", "line 1, column 1"),
        (
            "tz, 6, x7\n1, 1, 2\n",
            "line 1, column 3: period class `x7` is not a number",
        ),
        (
            "tz, 6, 7\n1, 1, 2\nbig, 1, 2\n",
            "line 3, column 1: Hs class `big` is not a number",
        ),
        (
            "tz, 6, 7\n1, 1, two\n",
            "line 2 (Hs 1 m), column 3 (tz 7 s): `two` is not a number",
        ),
        (
            "tz, 6, 7\n1, 1, \n",
            "line 2 (Hs 1 m), column 3 (tz 7 s): `` is not a number",
        ),
        (
            "tz, 6, 7\n1, 1, 2\n2, 1\n",
            "line 3 (Hs 2 m): 2 cells, expected 3",
        ),
        (
            "tz, 6, 7\n1, 1, 2, 3\n",
            "line 2 (Hs 1 m): 4 cells, expected 3",
        ),
        (
            "tz, 6, 7\n\n# c\n1, 1, -2\n",
            "line 4 (Hs 1 m), column 3 (tz 7 s): -2 is negative",
        ),
        (
            "tz, 6, 7\n1, inf, 2\n",
            "line 2 (Hs 1 m), column 2 (tz 6 s): inf is not a finite",
        ),
        (
            "tz, 6, 7\n1, NaN, 2\n",
            "column 2 (tz 6 s): NaN is not a finite number",
        ),
        (
            "tz, 6, 7\n1, 1, 2\n2, 1, 2\n1, 3, 4\n",
            "line 4 (Hs 1 m): Hs class 1 m repeats line 2",
        ),
        (
            "tp, 6, 7, 6\n1, 1, 2, 3\n",
            "line 1, column 4 (tp 6 s): tp class 6 s repeats column 2",
        ),
        (
            "tz, 6, -7\n1, 1, 2\n",
            "column 3 (tz -7 s): period class -7 s must be a finite",
        ),
        (
            "tz, 6, 0\n1, 1, 2\n",
            "period class 0 s must be a finite number > 0",
        ),
        (
            "tz, 6, 7\n-1, 1, 2\n",
            "line 2 (Hs -1 m): Hs class -1 m must be a finite",
        ),
        ("tz, 6, 7\n1, 0, 0\n2, 0, 0\n", "every cell is zero"),
        (
            "tz probability, 6, 7\n1, 0.5, 0.4\n",
            "the probabilities sum to 0.9, expected 1",
        ),
        (
            "tz probability, 6, 7\n1, 50, 50\n",
            "sum to 100, expected 1 within 0.001",
        ),
    ];
    for (text, want) in cases {
        let e = err(text);
        assert!(e.starts_with("scatter diagram t.csv"), "{e}");
        assert!(
            e.contains(want),
            "table {text:?}\nexpected `{want}` in: {e}"
        );
    }
}

/// The programmatic constructor checks the same things and names rows and columns.
#[test]
fn constructor_checks() {
    let e = ScatterDiagram::new(
        "mine",
        PeriodKind::Tz,
        Cells::Counts,
        vec![1.0, 2.0],
        vec![6.0, 7.0],
        vec![vec![1.0, 2.0], vec![3.0, -4.0]],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("row 2 (Hs 2 m), column 2 (tz 7 s): -4 is negative"),
        "{e}"
    );
    let e = ScatterDiagram::new(
        "mine",
        PeriodKind::Tz,
        Cells::Counts,
        vec![1.0, 2.0],
        vec![6.0, 7.0],
        vec![vec![1.0, 2.0], vec![3.0]],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("row 2 (Hs 2 m): 1 cells, expected 2"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A random table of counts parses, sums to one, survives writing as probabilities and
    /// reading back, and a cell replaced by a word or a negative number is an error naming
    /// exactly that line and column.
    #[test]
    fn random_tables(rows in 1usize..7, cols in 1usize..7,
                     cells in prop::collection::vec(0.0f64..1000.0, 49),
                     bad in (0usize..7, 0usize..7), word in prop::bool::ANY) {
        let hs: Vec<f64> = (0..rows).map(|i| 0.5 + i as f64).collect();
        let tz: Vec<f64> = (0..cols).map(|j| 3.5 + j as f64).collect();
        let mut text = String::from("tz");
        for t in &tz { text.push_str(&format!(", {t}")); }
        text.push('\n');
        let mut lines = vec![text.clone()];
        for (i, h) in hs.iter().enumerate() {
            let mut l = h.to_string();
            for j in 0..cols { l.push_str(&format!(", {}", cells[i * 7 + j] + 1.0)); }
            l.push('\n');
            lines.push(l);
        }
        let good = lines.concat();
        let d = parse(&good).unwrap();
        let s: f64 = d.probability.iter().flatten().sum();
        prop_assert!((s - 1.0).abs() < 1e-12);
        let back = parse(&d.to_csv()).unwrap();
        for (a, b) in back.probability.iter().flatten().zip(d.probability.iter().flatten()) {
            prop_assert!((a - b).abs() <= 1e-14);
        }
        let (bi, bj) = (bad.0 % rows, bad.1 % cols);
        let mut l = hs[bi].to_string();
        for j in 0..cols {
            if j == bj {
                l.push_str(if word { ", many" } else { ", -3" });
            } else {
                l.push_str(", 1");
            }
        }
        l.push('\n');
        lines[bi + 1] = l;
        let e = err(&lines.concat());
        let want = format!("line {} (Hs {} m), column {} (tz {} s)", bi + 2, hs[bi], bj + 2, tz[bj]);
        prop_assert!(e.contains(&want), "expected `{}` in {}", want, e);
    }
}
