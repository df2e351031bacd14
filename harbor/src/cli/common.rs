//! What the subcommands share: the scenario file and its overrides, the checks of flags
//! against the shared [`harbor::limits`], fallible writes to standard output, the exit of a
//! failed run, the progress display, and the settings recorded with every result.

use harbor::config::{MethodName, RaoSource, Scenario, TrolleyMode};
use harbor::limits::{self, Limit};
use harbor::ship::Vessel;
use harbor::sim::scenario::{self, Setup};
use std::fmt;
use std::io::{self, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Scenario file and the overrides every simulation subcommand accepts. A flag overrides
/// the file; the defaults shown are those of a scenario without the key.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ScenarioArgs {
    /// Scenario TOML file; every key defaults to the paper's case. Examples, one per model
    /// and trolley mode, in harbor/scenarios/: crane_free, crane_trolley_held, crane_pd,
    /// crane_held, crane6_hoisting, crane6_damping, crane_gantry_lqr, crane_gantry_move
    /// (.toml).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Any key of the scenario as TABLE.KEY=VALUE (repeatable), e.g. --set crane.l=6
    /// --set hoist.profile=move; VALUE is TOML, a bare word a string. Overrides the file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// WAMIT `.4` RAO file instead of the built-in vessel [default: built-in].
    #[arg(long, value_name = "FILE", conflicts_with = "wamit")]
    pub rao: Option<PathBuf>,
    /// WAMIT coefficient files PREFIX.1, .3, .hst, .frc (.out or .gdf) instead of the
    /// built-in vessel: the RAOs are solved from them.
    #[arg(long, value_name = "PREFIX")]
    pub wamit: Option<PathBuf>,
    /// Significant wave height H_1/3 (m) [default: 0.88].
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub hs: Option<f64>,
    /// Mean wave period T1 (s) [default: 5.79, from Tp = 7.5].
    #[arg(
        long,
        value_name = "T",
        conflicts_with = "tp",
        allow_negative_numbers = true
    )]
    pub t1: Option<f64>,
    /// Modal (peak) wave period Tp (s), T1 = 0.772 Tp [default: 7.5].
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub tp: Option<f64>,
    /// Number of wave components [default: 100].
    #[arg(long, value_name = "N")]
    pub components: Option<u64>,
    /// Simulated time (s) [default: 600].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// The model of the generated crate: crane (the paper's, 3 ship motions), crane_held
    /// (trolley braked), crane6 (6 ship motions, hoisting, damping), crane_gantry (gantry x
    /// and trolley y driven; `harbor control` takes it when no model is given) [default:
    /// crane].
    #[arg(long, value_name = "NAME")]
    pub model: Option<String>,
    /// Trolley: free (f_y = 0), held (braked), pd (a PD law on y) [default: free, or held
    /// for crane_held].
    #[arg(long, value_name = "MODE")]
    pub trolley: Option<TrolleyMode>,
    /// Integrator: rk4 (fixed step) or dopri5 (adaptive) [default: rk4].
    #[arg(long, value_name = "METHOD")]
    pub method: Option<MethodName>,
    /// RK4 step (s) [default: 0.01].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Sway damping ratio zeta, b = 2 zeta m_p l^2 sqrt(g / l) (crane6) [default: 0].
    #[arg(long, value_name = "ZETA", allow_negative_numbers = true)]
    pub damping: Option<f64>,
}

/// `v` of flag `flag` checked against `limit`; the error shows the flag and the range.
pub fn check_flag(limit: Limit, flag: &str, v: f64) -> Result<f64, String> {
    limit.check(flag, v).map_err(|e| e.to_string())
}

/// [`check_flag`] for counts and seeds.
pub fn check_count(limit: Limit, flag: &str, v: u64) -> Result<u64, String> {
    limit.check_integer(flag, v).map_err(|e| e.to_string())
}

/// One value given on the command line for a scenario key.
struct Setting {
    /// `sea.hs`.
    key: String,
    /// A second key the setting clears (`--t1` clears `sea.tp`).
    clears: Option<&'static str>,
    /// Where it came from, for errors: `--hs` or `--set sea.hs=1`.
    origin: String,
    value: toml::Value,
}

/// Scenario-level flags of a subcommand beyond [`ScenarioArgs`] (`simulate --heading`).
#[derive(Clone, Copy, Debug, Default)]
pub struct SeaFlags {
    pub heading: Option<f64>,
    pub seed: Option<u64>,
}

/// The value of a `--set` argument: TOML, or else the text as a string.
fn toml_value(text: &str) -> toml::Value {
    format!("v = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

fn integer(v: u64) -> toml::Value {
    // Every count and seed is checked against a limit below 2^53 first.
    toml::Value::Integer(i64::try_from(v).unwrap_or(i64::MAX))
}

/// The keys of `message` annotated with where their values came from.
fn annotate(message: &str, settings: &[Setting]) -> String {
    let mut m = message.to_string();
    for s in settings {
        if let Some(at) = word(&m, &s.key) {
            m.insert_str(at + s.key.len(), &format!(" ({})", s.origin));
        }
    }
    m
}

/// The first place of `key` in `text` as a whole key (not part of a longer name).
fn word(text: &str, key: &str) -> Option<usize> {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '.';
    let mut from = 0;
    while let Some(i) = text[from..].find(key) {
        let at = from + i;
        let before = text[..at].chars().next_back();
        let after = text[at + key.len()..].chars().next();
        if !before.is_some_and(ident) && !after.is_some_and(ident) {
            return Some(at);
        }
        from = at + key.len();
    }
    None
}

impl ScenarioArgs {
    /// The scenario of the file (or the default) with the overrides applied, checked.
    pub fn scenario(&self) -> Result<Scenario, String> {
        self.scenario_with(SeaFlags::default())
    }

    /// The settings of the flags, each checked against its limit and named by its flag.
    fn flag_settings(&self, sea: SeaFlags) -> Result<Vec<Setting>, String> {
        let mut out = Vec::new();
        let mut push = |key: &str, clears, flag: &str, value| {
            out.push(Setting {
                key: key.to_string(),
                clears,
                origin: flag.to_string(),
                value,
            })
        };
        let float = |limit: Limit, flag: &str, v: f64| -> Result<toml::Value, String> {
            check_flag(limit, flag, v).map(toml::Value::Float)
        };
        if let Some(v) = self.hs {
            push("sea.hs", None, "--hs", float(limits::HS, "--hs", v)?);
        }
        if let Some(v) = self.t1 {
            push(
                "sea.t1",
                Some("sea.tp"),
                "--t1",
                float(limits::T1, "--t1", v)?,
            );
        }
        if let Some(v) = self.tp {
            push(
                "sea.tp",
                Some("sea.t1"),
                "--tp",
                float(limits::TP, "--tp", v)?,
            );
        }
        if let Some(v) = sea.heading {
            let v = float(limits::HEADING, "--heading", v)?;
            push("sea.heading", None, "--heading", v);
        }
        if let Some(v) = sea.seed {
            let v = integer(check_count(limits::SEED, "--seed", v)?);
            push("sea.seed", None, "--seed", v);
        }
        if let Some(v) = self.components {
            let v = integer(check_count(limits::COMPONENTS, "--components", v)?);
            push("sea.components", None, "--components", v);
        }
        if let Some(v) = self.duration {
            let v = float(limits::DURATION, "--duration", v)?;
            push("simulation.duration", None, "--duration", v);
        }
        if let Some(v) = self.step {
            let v = float(limits::STEP, "--step", v)?;
            push("simulation.step", None, "--step", v);
        }
        if let Some(v) = self.damping {
            let v = float(limits::DAMPING, "--damping", v)?;
            push("crane.damping", None, "--damping", v);
        }
        if let Some(m) = &self.model {
            push(
                "crane.model",
                None,
                "--model",
                toml::Value::String(m.clone()),
            );
        }
        if let Some(t) = self.trolley {
            push(
                "trolley.mode",
                None,
                "--trolley",
                toml::Value::String(t.to_string()),
            );
        }
        if let Some(m) = self.method {
            let name = match m {
                MethodName::Rk4 => "rk4",
                MethodName::Dopri5 => "dopri5",
            };
            push(
                "simulation.method",
                None,
                "--method",
                toml::Value::String(name.into()),
            );
        }
        Ok(out)
    }

    /// The `--set` arguments, each checked to name a key of the scenario with a value of its
    /// type.
    fn set_settings(&self) -> Result<Vec<Setting>, String> {
        let mut out = Vec::new();
        for arg in &self.set {
            let origin = format!("--set {arg}");
            let (key, text) = arg
                .split_once('=')
                .ok_or_else(|| format!("{origin}: expected TABLE.KEY=VALUE, e.g. crane.l=6"))?;
            let key = key.trim();
            let (table, name) = key
                .split_once('.')
                .filter(|(t, k)| !t.is_empty() && !k.is_empty() && !k.contains('.'))
                .ok_or_else(|| {
                    format!("{origin}: {key:?} is not TABLE.KEY (e.g. crane.l, sea.seed)")
                })?;
            if table == "vessel" {
                return Err(format!(
                    "{origin}: give the vessel with --rao FILE or --wamit PREFIX (paths on the \
                     command line are relative to the working directory)"
                ));
            }
            let value = toml_value(text.trim());
            let mut one = toml::Table::new();
            let mut inner = toml::Table::new();
            inner.insert(name.to_string(), value.clone());
            one.insert(table.to_string(), toml::Value::Table(inner));
            toml::Value::Table(one)
                .try_into::<Scenario>()
                .map_err(|e| {
                    format!("{origin}: {}", e.to_string().trim_end().replace('\n', " "))
                })?;
            out.push(Setting {
                key: key.to_string(),
                clears: None,
                origin,
                value,
            });
        }
        Ok(out)
    }

    /// The scenario of the file (or the default), the `--set` values and the flags applied in
    /// this order, checked as a whole; `sea` adds a subcommand's own flags. Errors name the
    /// flag, the `--set` argument or the file (and key) that gave the value.
    pub fn scenario_with(&self, sea: SeaFlags) -> Result<Scenario, String> {
        let flags = self.flag_settings(sea)?;
        let sets = self.set_settings()?;
        let settings: Vec<Setting> = sets.into_iter().chain(flags).collect();
        for (i, a) in settings.iter().enumerate() {
            for b in &settings[..i] {
                let keys = |s: &'_ Setting| -> Vec<String> {
                    std::iter::once(s.key.clone())
                        .chain(s.clears.map(String::from))
                        .collect()
                };
                if let Some(k) = keys(a).into_iter().find(|k| keys(b).contains(k)) {
                    return Err(format!(
                        "{} and {} both set {k}; give one",
                        b.origin, a.origin
                    ));
                }
            }
        }
        // The file alone first, so that its errors name it and its keys.
        let mut table = match &self.config {
            Some(p) => {
                Scenario::load(p).map_err(|e| e.to_string())?;
                std::fs::read_to_string(p)
                    .map_err(|e| format!("{}: cannot read: {e}", p.display()))?
                    .parse::<toml::Table>()
                    .map_err(|e| format!("{}: {e}", p.display()))?
            }
            None => toml::Table::new(),
        };
        for s in &settings {
            let (t, k) = s.key.split_once('.').unwrap_or(("", &s.key));
            let entry = table
                .entry(t.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let toml::Value::Table(entry) = entry else {
                return Err(format!("scenario: {t} is not a table"));
            };
            entry.insert(k.to_string(), s.value.clone());
            if let Some(c) = s.clears
                && let Some((_, ck)) = c.split_once('.')
            {
                entry.remove(ck);
            }
        }
        let text = toml::to_string(&table).map_err(|e| format!("scenario: {e}"))?;
        let mut sc = Scenario::from_toml(&text, self.config.as_deref()).map_err(|e| {
            let message = annotate(&e.message, &settings);
            match &self.config {
                Some(p) => format!("{}: {message}", p.display()),
                None => format!("scenario: {message}"),
            }
        })?;
        // The one range config.rs does not check: a seed beyond what JSON keeps exactly.
        limits::SEED
            .check_integer("sea.seed", sc.sea.seed)
            .map_err(|e| {
                let message = annotate(&e.to_string(), &settings);
                match &self.config {
                    Some(p) => format!("{}: {message}", p.display()),
                    None => format!("scenario: {message}"),
                }
            })?;
        if let Some(p) = &self.rao {
            sc.vessel.rao = RaoSource::Wamit(p.clone());
        }
        if let Some(p) = &self.wamit {
            sc.vessel.rao = RaoSource::WamitCoefficients(p.clone());
        }
        Ok(sc)
    }

    /// The model, parameters and initial state of `sc` set up ([`scenario::setup`]); errors
    /// name the flag, `--set` argument or file that gave the key.
    pub fn setup(&self, sc: &Scenario, sea: SeaFlags) -> Result<Setup, String> {
        scenario::setup(sc).map_err(|e| self.explain(&e, sea))
    }

    /// The controller of `sc` for `setup` on `motion` ([`scenario::controller`]), errors
    /// explained as by [`Self::setup`].
    pub fn controller(
        &self,
        sc: &Scenario,
        setup: &Setup,
        motion: &harbor::ship::ShipMotionSource,
        sea: SeaFlags,
    ) -> Result<Box<dyn harbor::control::Controller>, String> {
        scenario::controller(sc, setup, motion).map_err(|e| self.explain(&e, sea))
    }

    /// `message` about a scenario key, naming where the key's value came from.
    fn explain(&self, message: &str, sea: SeaFlags) -> String {
        let mut settings = self.set_settings().unwrap_or_default();
        settings.extend(self.flag_settings(sea).unwrap_or_default());
        let m = annotate(message, &settings);
        match &self.config {
            Some(p) if m == message => format!("{}: {m}", p.display()),
            _ => m,
        }
    }

    /// The vessel of `sc`; a file that cannot be read is named with the flag or the scenario
    /// file that gave it (the path as resolved against the scenario file's directory).
    pub fn vessel(&self, sc: &Scenario) -> Result<Vessel, String> {
        scenario::load_vessel(&sc.vessel.rao).map_err(|e| {
            if self.rao.is_some() {
                e.replacen("vessel.rao:", "--rao:", 1)
            } else if self.wamit.is_some() {
                e.replacen("vessel.wamit:", "--wamit:", 1)
            } else if let Some(p) = &self.config {
                format!("{}: {e}", p.display())
            } else {
                e
            }
        })
    }
}

/// Standard output could not be written (full disk, a closed pipe).
#[derive(Debug)]
pub struct StdoutError(pub io::Error);

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write to standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

/// Writes `text` to standard output and flushes it; never panics.
pub fn print(text: &str) -> Result<(), StdoutError> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(StdoutError)
}

/// The exit status when standard output was closed by its reader (`harbor ... | head -1`):
/// 128 + SIGPIPE, what a shell reports for a program that the signal ended, without a message.
pub const CLOSED_PIPE: u8 = 141;

/// The exit of a failed subcommand: `error: ...` on standard error and status 1, or status
/// [`CLOSED_PIPE`] without a message when standard output was closed by its reader.
pub fn fail(e: &(dyn std::error::Error + 'static)) -> ExitCode {
    if let Some(s) = e.downcast_ref::<StdoutError>()
        && s.0.kind() == io::ErrorKind::BrokenPipe
    {
        return ExitCode::from(CLOSED_PIPE);
    }
    // Nothing is left to report to when standard error fails too: the status says it.
    let _ = writeln!(io::stderr(), "error: {e}");
    ExitCode::FAILURE
}

/// The exit after the command line was not parsed, or help or the version was asked for:
/// clap's message, and a failure to write it (help into a full disk) reported as such.
pub fn usage_exit(e: &clap::Error) -> ExitCode {
    let printed = e.print().and_then(|()| {
        if e.use_stderr() {
            io::stderr().flush()
        } else {
            io::stdout().flush()
        }
    });
    match printed {
        Err(io) if !e.use_stderr() => fail(&StdoutError(io)),
        _ => ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2)),
    }
}

/// Seconds before progress is shown: `HARBOR_PROGRESS_AFTER` (seconds, 0 or more), else 2.
fn progress_delay() -> Result<Duration, String> {
    match std::env::var("HARBOR_PROGRESS_AFTER") {
        Err(std::env::VarError::NotPresent) => Ok(Duration::from_secs(2)),
        Err(std::env::VarError::NotUnicode(v)) => Err(format!(
            "HARBOR_PROGRESS_AFTER = {v:?}: expected seconds, e.g. 0 or 2"
        )),
        Ok(text) => text
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|s| s.is_finite() && (0.0..=1e9).contains(s))
            .map(Duration::from_secs_f64)
            .ok_or_else(|| {
                format!("HARBOR_PROGRESS_AFTER = {text:?}: expected seconds, e.g. 0 or 2")
            }),
    }
}

/// Seconds between the plain progress lines written when standard error is not a terminal.
const LINE_EVERY: Duration = Duration::from_secs(5);

/// How often the display is refreshed while nothing reports (a vessel being built).
const TICK: Duration = Duration::from_millis(250);

/// What a progress display counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Counting {
    /// Runs of a study, of a total.
    Runs,
    /// Thousandths of one run.
    Fraction,
}

#[derive(Default)]
struct ProgressState {
    done: u64,
    /// What is being done before the counting starts ("building the vessel").
    stage: Option<String>,
    bar: Option<indicatif::ProgressBar>,
    last_line: Option<Instant>,
    /// The stage of the last line written: a new stage gets a line at once.
    stage_written: Option<String>,
    finished: bool,
}

struct Inner {
    what: &'static str,
    counting: Counting,
    total: u64,
    start: Instant,
    delay: Duration,
    terminal: bool,
    state: Mutex<ProgressState>,
}

/// Progress of a long computation on standard error, shown once it has taken about two
/// seconds (`HARBOR_PROGRESS_AFTER` seconds): a bar on a terminal, else a plain line every
/// five seconds, at every change of stage and at the end. Shareable between threads; a ticker thread keeps it
/// current while nothing reports.
pub struct Progress {
    inner: std::sync::Arc<Inner>,
    stop: Option<std::sync::mpsc::Sender<()>>,
    ticker: Option<std::thread::JoinHandle<()>>,
}

fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 60.0 {
        format!("{s:.0} s")
    } else {
        format!("{:.0} min {:.0} s", (s / 60.0).floor(), s % 60.0)
    }
}

impl Progress {
    fn new(what: &'static str, counting: Counting, total: u64) -> Result<Progress, String> {
        let inner = std::sync::Arc::new(Inner {
            what,
            counting,
            total: total.max(1),
            start: Instant::now(),
            delay: progress_delay()?,
            terminal: io::stderr().is_terminal(),
            state: Mutex::new(ProgressState::default()),
        });
        let (stop, stopped) = std::sync::mpsc::channel::<()>();
        let shared = inner.clone();
        // Without a thread there is only no display while nothing reports.
        let ticker = std::thread::Builder::new()
            .name("progress".into())
            .spawn(move || {
                while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
                    stopped.recv_timeout(TICK)
                {
                    shared.update(|_| {});
                }
            })
            .ok();
        Ok(Progress {
            inner,
            stop: Some(stop),
            ticker,
        })
    }

    /// Progress over `total` runs.
    pub fn runs(what: &'static str, total: u64) -> Result<Progress, String> {
        Progress::new(what, Counting::Runs, total)
    }

    /// Progress through one run, given as a fraction done.
    pub fn fraction(what: &'static str) -> Result<Progress, String> {
        Progress::new(what, Counting::Fraction, 1000)
    }

    /// What is being done before anything is counted (`None`: the counting itself).
    pub fn stage(&self, stage: Option<&str>) {
        self.inner.update(|st| st.stage = stage.map(String::from));
    }

    /// One more run done.
    pub fn inc(&self) {
        let total = self.inner.total;
        self.inner.update(|st| {
            st.stage = None;
            st.done = (st.done + 1).min(total);
        });
    }

    /// The fraction `f` of the run done.
    pub fn set_fraction(&self, f: f64) {
        let total = self.inner.total;
        self.inner.update(|st| {
            st.stage = None;
            st.done = ((f.clamp(0.0, 1.0) * total as f64).round() as u64).min(total);
        });
    }

    /// The end: the bar cleared, or a last line when progress lines were written.
    pub fn finish(&self) {
        let inner = &self.inner;
        let mut st = inner.state.lock().unwrap_or_else(|p| p.into_inner());
        if st.finished {
            return;
        }
        st.finished = true;
        if let Some(bar) = st.bar.take() {
            bar.finish_and_clear();
        } else if st.last_line.is_some() {
            let _ = writeln!(
                io::stderr(),
                "{}: done in {}",
                inner.what,
                seconds(inner.start.elapsed())
            );
        }
    }
}

impl Inner {
    fn update(&self, change: impl FnOnce(&mut ProgressState)) {
        let mut st = self.state.lock().unwrap_or_else(|p| p.into_inner());
        change(&mut st);
        self.show(&mut st);
    }

    fn line(&self, st: &ProgressState, elapsed: Duration) -> String {
        let done = st.done;
        if let Some(stage) = &st.stage {
            return format!("{}: {stage}, {} elapsed", self.what, seconds(elapsed));
        }
        let pct = 100.0 * done as f64 / self.total as f64;
        let mut s = match self.counting {
            Counting::Runs => format!(
                "{}: {done} of {} runs ({pct:.0} %), {} elapsed",
                self.what,
                self.total,
                seconds(elapsed)
            ),
            Counting::Fraction => {
                format!("{}: {pct:.0} %, {} elapsed", self.what, seconds(elapsed))
            }
        };
        if done > 0 && done < self.total {
            let left = elapsed.mul_f64((self.total - done) as f64 / done as f64);
            s.push_str(&format!(", about {} left", seconds(left)));
        }
        s
    }

    fn show(&self, st: &mut ProgressState) {
        let elapsed = self.start.elapsed();
        if st.finished || elapsed < self.delay {
            return;
        }
        if self.terminal {
            let bar = st.bar.get_or_insert_with(|| {
                let template = match self.counting {
                    Counting::Runs => {
                        "{prefix}: {bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta} {msg}"
                    }
                    Counting::Fraction => {
                        "{prefix}: {bar:40} {percent} %, {elapsed} elapsed, eta {eta} {msg}"
                    }
                };
                let bar = indicatif::ProgressBar::with_draw_target(
                    Some(self.total),
                    indicatif::ProgressDrawTarget::stderr(),
                );
                if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
                    bar.set_style(style);
                }
                bar.set_prefix(self.what);
                bar
            });
            bar.set_message(st.stage.clone().unwrap_or_default());
            bar.set_position(st.done);
        } else if st.last_line.is_none()
            || st.stage != st.stage_written
            || st.last_line.is_some_and(|t| t.elapsed() >= LINE_EVERY)
        {
            // A progress line that cannot be written is no reason to stop the run.
            let _ = writeln!(io::stderr(), "{}", self.line(st, elapsed));
            st.last_line = Some(Instant::now());
            st.stage_written = st.stage.clone();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(t) = self.ticker.take() {
            let _ = t.join();
        }
        // A failed run leaves no bar behind; its error follows on a clean line.
        let mut st = self.inner.state.lock().unwrap_or_else(|p| p.into_inner());
        st.finished = true;
        if let Some(bar) = st.bar.take() {
            bar.finish_and_clear();
        }
    }
}

/// The values of the model's parameters as set for the run, `{name: {value, unit}}`.
pub fn parameters_json(m: &dyn harbor_eom::Model) -> serde_json::Value {
    let mut parameters = serde_json::Map::new();
    for q in m.parameters() {
        if let Some(v) = m.parameter(q.name) {
            parameters.insert(
                q.name.into(),
                serde_json::json!({"value": v, "unit": q.unit}),
            );
        }
    }
    serde_json::Value::Object(parameters)
}

/// The settings of a run as recorded in its results: the program's version, the model and
/// the values of its parameters, the integration method with its step or tolerances, the
/// trolley, hoisting, sea, initial state and output interval.
pub fn settings_json(sc: &Scenario, setup: &Setup, vessel: &Vessel) -> serde_json::Value {
    use serde_json::json;
    let m = &*setup.model;
    let parameters = parameters_json(m);
    let s = &sc.simulation;
    let integration = match s.method {
        MethodName::Rk4 => json!({"method": "rk4", "step_s": s.step}),
        MethodName::Dopri5 => json!({
            "method": "dopri5", "rtol": s.rtol, "atol": s.atol, "max_step_s": s.max_step,
        }),
    };
    let t = &sc.trolley;
    let trolley = match setup.trolley {
        TrolleyMode::Pd => json!({
            "mode": "pd", "y0_m": t.y0, "set_point_m": t.set_point,
            "kp_n_per_m": t.kp, "kd_n_s_per_m": t.kd,
        }),
        mode => json!({"mode": mode.to_string(), "y0_m": t.y0}),
    };
    let h = &sc.hoist;
    let hoist = match h.profile {
        harbor::config::HoistProfile::Constant => json!({"profile": "constant", "l_m": sc.crane.l}),
        harbor::config::HoistProfile::Move => json!({
            "profile": "move", "from_m": sc.crane.l, "to_m": h.to, "speed_m_per_s": h.speed,
            "accel_m_per_s2": h.accel, "start_s": h.start,
        }),
    };
    let i = &sc.initial;
    let mut out = json!({
        "harbor_version": env!("CARGO_PKG_VERSION"),
        "model": m.name(),
        "parameters": parameters,
        "damping_ratio": sc.crane.damping,
        "trolley": trolley,
        "hoist": hoist,
        "vessel": harbor::ship::RaoSource::name(vessel),
        "hs_m": sc.sea.hs,
        "t1_s": harbor::sim::output::round6(sc.sea.mean_period()),
        "components": sc.sea.components,
        "duration_s": s.duration,
        "output_interval_s": sc.output.interval,
        "initial": {
            "theta_deg": i.theta, "delta_deg": i.delta, "theta_rate_deg_per_s": i.theta_rate,
            "delta_rate_deg_per_s": i.delta_rate, "y_rate_m_per_s": i.y_rate,
        },
    });
    let k = &sc.control;
    if k.mode != harbor::config::ControlMode::None
        && let Some(o) = out.as_object_mut()
    {
        let mv = &k.travel;
        o.insert(
            "control".into(),
            json!({
                "mode": k.mode.to_string(), "sway_max_deg": k.sway_max,
                "travel_max_m": k.travel_max, "speed_max_m_per_s": k.speed_max,
                "force_g": k.force_g, "travel_limit_m": k.travel_limit,
                "servo_frequency_rad_per_s": k.servo_frequency,
                "feedforward": k.feedforward.to_string(),
                "sample_interval_s": k.sample_interval,
                "move": mv.coordinate.as_ref().map(|c| json!({
                    "coordinate": c, "distance": mv.distance, "duration_s": mv.duration,
                    "ramp_s": mv.ramp, "start_s": mv.start,
                    "shaper": mv.shaper.to_string(),
                })),
            }),
        );
    }
    if let (Some(o), serde_json::Value::Object(int)) = (out.as_object_mut(), integration) {
        o.extend(int);
    }
    out
}
