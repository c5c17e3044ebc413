//! Many runs of one scenario: the pure parts of `halfstep sweep`, shared with the Python
//! package and the Ray driver so that all of them write the same lines.
//!
//! The API (its signatures are kept stable; a change is noted in ARCHITECTURE.md):
//!
//! ```text
//! Scenario::set_path(&mut self, path: &str, value: &ParamValue) -> Result<()>
//! Scenario::with_values(&self, values: &[(&str, &ParamValue)]) -> Result<Scenario>
//! Scenario::get_path(&self, path: &str) -> Result<toml::Value>
//! Scenario::leaf_paths(&self) -> Vec<String>
//! ParamValue::{Bool(bool), Int(i64), Float(f64), Text(String)}   (From<f64|i64|bool|&str>)
//! Param::parse(spec: &str) -> Result<Param>          PATH=START:STOP:N | PATH=a,b,c
//! Plan::new(base: &Scenario, params: Vec<Param>, sampling: Sampling,
//!           controllers: Vec<Controller>) -> Result<Plan>
//! Sampling::{Grid, Random { n: usize, seed: u64 }}
//! Sampling::from_flags(random: Option<usize>, seed: Option<u64>) -> Result<Sampling>
//! Plan::shard(&self, shard: Shard) -> impl Iterator<Item = &Point>
//! Shard::parse(s: &str) -> Result<Shard>             I/N
//! parse_controllers(list: &str) -> Result<Vec<Controller>>   baseline,zmp_only,pid,fuzzy
//! ReferenceCache::new() -> ReferenceCache             (Sync: share it across threads)
//! run_point(base: &Scenario, plan: &Plan, point: &Point, cache: &ReferenceCache)
//!           -> serde_json::Value                      one line, never an error
//! line_text(line: &serde_json::Value) -> String       the line as the file holds it
//! run_parallel(base, plan, points: &[&Point], threads, cache,
//!              on_line: impl FnMut(&Point, serde_json::Value) -> Result<()>) -> Result<()>
//! resume(text: &str, name: &str, plan: &Plan) -> Result<Resume>
//! reference_key(sc: &Scenario) -> Option<u64>
//! ```
//!
//! Paths are dotted, as the TOML file spells them, array elements by index
//! (`control.zmp_pid.kp.2.max`, `perturbation.offsets_deg.9`); every value set goes through the
//! scenario file's serde and [`validate`](crate::scenario::Scenario::validate). Errors name
//! the CLI flag they come from (`--param`, `--shard`, `--random`, `--resume`,
//! `--controllers`), so that the binary and the Python package say the same thing.
//!
//! A line (an object, keys sorted): `index`, `params` (path → value), `controller`, `status`
//! (`ok`, `invalid`: the point's scenario fails validation, `failed`: the model, the reference
//! or the run refused it), `outcome`, `balance_kept`, every other `run --json` metric key (on
//! `ok` only), `scenario`, `scenario_hash` (of the point's scenario), `halfstep_version`.

mod cache;
mod path;
mod plan;
mod run;

pub use cache::{ReferenceCache, Solved, reference_bytes, reference_key};
pub use path::{ParamValue, canonical, convert, edit_distance, nearest, segments};
pub use plan::{
    MAX_POINTS, Param, Plan, Point, Sampling, Shard, Values, latin_hypercube, parse_controllers,
};
pub use run::{Resume, VERSION, line_text, resume, run_parallel, run_point};
