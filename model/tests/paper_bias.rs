use derive::{Expr, simplify};
use model::crane;

#[test]
fn explore() {
    let eom = crane().equations_of_motion();
    for (i, c) in eom.bias.iter().enumerate() {
        println!("ROW {i}: {} terms", c.terms().len());
        for (t, k) in c.terms() {
            println!("   {k} * {t}");
        }
    }
    let _ = simplify(Expr::ZERO);
}
