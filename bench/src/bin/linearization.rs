//! `cargo run --release -p bench --bin linearization -- [--n N] [--runs R] [--run-ms MS] [--seed S]`

fn main() {
    let opt = match bench::eom::Options::from_args(std::env::args().skip(1)) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    if let Err(e) = bench::lin::run(opt) {
        eprintln!("linearization: {e}");
        std::process::exit(1);
    }
}
