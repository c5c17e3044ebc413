//! The sweep's points: parameter specs, the grid (cartesian product) or a Latin hypercube, the
//! controllers, and shards.

use super::path::{ParamValue, canonical, convert};
use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::sensing::SplitMix64;
use crate::sim::Controller;

/// Most points one sweep may have (grid product or `--random N`, times the controllers).
pub const MAX_POINTS: usize = 10_000_000;

/// The values of one parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// `START:STOP:N`: N values evenly spaced from START to STOP, both included (N = 1: START).
    Grid {
        /// First value.
        start: f64,
        /// Last value.
        stop: f64,
        /// How many values (≥ 1).
        n: usize,
    },
    /// `a,b,c`: the values as given.
    List(Vec<ParamValue>),
}

/// One `--param PATH=…`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The dotted path, canonical (`control.zmp_pid.kp.2.max`).
    pub path: String,
    /// Its values.
    pub values: Values,
}

fn bad(msg: impl Into<String>) -> Error {
    Error::input("--param", msg)
}

/// A list item as typed as it reads: a number, a flag, else text.
fn item(t: &str) -> ParamValue {
    let t = t.trim();
    if let Ok(i) = t.parse::<i64>() {
        ParamValue::Int(i)
    } else if let Ok(x) = t.parse::<f64>() {
        ParamValue::Float(x)
    } else if t == "true" || t == "false" {
        ParamValue::Bool(t == "true")
    } else {
        ParamValue::Text(t.to_string())
    }
}

impl Param {
    /// Parses `PATH=START:STOP:N` (a grid) or `PATH=a,b,c` (a list; one value is a list of one).
    pub fn parse(spec: &str) -> Result<Param> {
        let Some((path, rhs)) = spec.split_once('=') else {
            return Err(bad(format!(
                "`{spec}`: expected PATH=START:STOP:N or PATH=a,b,c"
            )));
        };
        let path = canonical(path);
        if path.is_empty() || path.split('.').any(str::is_empty) {
            return Err(bad(format!("`{spec}`: empty path")));
        }
        let rhs = rhs.trim();
        let values = if rhs.contains(':') {
            let parts: Vec<&str> = rhs.split(':').map(str::trim).collect();
            let num = |t: &str| -> Result<f64> {
                t.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(format!("`{spec}`: `{t}` is not a finite number")))
            };
            let [a, b, n] = parts[..] else {
                return Err(bad(format!("`{spec}`: a grid is START:STOP:N")));
            };
            let (start, stop) = (num(a)?, num(b)?);
            let n: usize = n.parse().ok().filter(|&n| n >= 1).ok_or_else(|| {
                bad(format!(
                    "`{spec}`: N must be a whole number >= 1, got `{n}`"
                ))
            })?;
            if start > stop {
                return Err(bad(format!("`{spec}`: START {start} is above STOP {stop}")));
            }
            Values::Grid { start, stop, n }
        } else {
            let items: Vec<ParamValue> = rhs.split(',').map(item).collect();
            if rhs.is_empty() || items.iter().any(|v| *v == ParamValue::Text(String::new())) {
                return Err(bad(format!("`{spec}`: empty value")));
            }
            Values::List(items)
        };
        Ok(Param { path, values })
    }

    /// How many values (a grid's N, a list's length).
    pub fn len(&self) -> usize {
        match &self.values {
            Values::Grid { n, .. } => *n,
            Values::List(v) => v.len(),
        }
    }

    /// Whether it has no value (never, once parsed).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The k-th grid or list value.
    pub fn value(&self, k: usize) -> ParamValue {
        match &self.values {
            Values::Grid { start, n: 1, .. } => ParamValue::Float(*start),
            Values::Grid { start, stop, n } => ParamValue::Float(if k + 1 == *n {
                *stop
            } else {
                start + (stop - start) * k as f64 / (*n - 1) as f64
            }),
            Values::List(v) => v[k].clone(),
        }
    }

    /// The value at x ∈ [0, 1) of a Latin-hypercube draw: START + (STOP − START)·x for a
    /// grid, the ⌊x·len⌋-th item for a list.
    pub fn at(&self, x: f64) -> ParamValue {
        match &self.values {
            Values::Grid { start, stop, .. } => ParamValue::Float(start + (stop - start) * x),
            Values::List(v) => v[((x * v.len() as f64) as usize).min(v.len() - 1)].clone(),
        }
    }
}

/// Parses `--controllers baseline,zmp_only,pid,fuzzy` (any subset, in the order given).
pub fn parse_controllers(list: &str) -> Result<Vec<Controller>> {
    list.split(',')
        .map(|n| {
            let n = n.trim().to_ascii_lowercase();
            Controller::ALL5
                .into_iter()
                .find(|c| c.name() == n)
                .ok_or_else(|| {
                    Error::input(
                        "--controllers",
                        format!(
                            "unknown controller `{n}` (expected baseline, zmp_only, pid, fuzzy, capture_step)"
                        ),
                    )
                })
        })
        .collect()
}

/// How the points are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// The cartesian product of the parameters' values.
    Grid,
    /// `--random N --seed S`: a Latin hypercube of N samples over the parameters' ranges.
    Random {
        /// Samples.
        n: usize,
        /// Seed of the generator.
        seed: u64,
    },
}

impl Sampling {
    /// The sampling that the flags `--random N` and `--seed S` ask for (a seed alone is an
    /// error; no seed means 0). The CLI and the Python package both call it.
    pub fn from_flags(random: Option<usize>, seed: Option<u64>) -> Result<Sampling> {
        match (random, seed) {
            (Some(n), seed) => Ok(Sampling::Random {
                n,
                seed: seed.unwrap_or(0),
            }),
            (None, Some(_)) => Err(Error::input("--seed", "only with --random N")),
            (None, None) => Ok(Sampling::Grid),
        }
    }
}

/// One run of the sweep: its index in the point list, one value per parameter, the controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Position in [`Plan::points`] (0-based).
    pub index: usize,
    /// One value per [`Plan::params`], in their order.
    pub values: Vec<ParamValue>,
    /// Which terms of Eq. 1 run.
    pub controller: Controller,
}

/// `--shard I/N`: every N-th point starting at I.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// I, 0-based, < N.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep (0/1).
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (0 ≤ I < N).
    pub fn parse(s: &str) -> Result<Shard> {
        let err = |m: &str| Error::input("--shard", format!("`{s}`: {m}"));
        let (i, n) = s.split_once('/').ok_or_else(|| err("expected I/N"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| err("I is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| err("N is not a whole number"))?;
        if n == 0 {
            return Err(err("N must be at least 1"));
        }
        if i >= n {
            return Err(err("I must be below N (shards are 0/N … N-1/N)"));
        }
        Ok(Shard { index: i, count: n })
    }

    /// Whether the point with this index is in the shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

/// A sweep's whole point list.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The parameters, in the order given.
    pub params: Vec<Param>,
    /// The controllers, in the order given.
    pub controllers: Vec<Controller>,
    /// Every point, by index.
    pub points: Vec<Point>,
}

/// The Latin hypercube: `n` samples of `dims` coordinates in [0, 1); per dimension every
/// stratum [k/n, (k+1)/n) holds exactly one sample. Draws, in order: per dimension a
/// Fisher–Yates permutation of the strata, then one uniform offset per sample.
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut out = vec![vec![0.0; dims]; n];
    for d in 0..dims {
        let mut strata: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            strata.swap(i, rng.below(i + 1));
        }
        for (s, &k) in strata.iter().enumerate() {
            out[s][d] = (k as f64 + rng.next_f64()) / n as f64;
        }
    }
    out
}

impl Plan {
    /// The point list. Grid: the cartesian product, the first parameter varying slowest and the
    /// controllers fastest (index = ((i₁·n₂ + i₂)·n₃ + …)·n_c + c). Random: sample s of the Latin
    /// hypercube × the controllers (index = s·n_c + c). Checks every value against `base`: the
    /// path exists (else the nearest are named), each value has the leaf's type, and each list
    /// item and grid end (START, STOP) alone passes validation.
    pub fn new(
        base: &Scenario,
        params: Vec<Param>,
        sampling: Sampling,
        controllers: Vec<Controller>,
    ) -> Result<Plan> {
        if controllers.is_empty() {
            return Err(Error::input(
                "--controllers",
                "expected at least one controller",
            ));
        }
        for (i, p) in params.iter().enumerate() {
            if params[..i].iter().any(|q| q.path == p.path) {
                return Err(bad(format!("{} is given twice", p.path)));
            }
            let leaf = base.get_path(&p.path).map_err(|e| bad(e.to_string()))?;
            let ends: Vec<ParamValue> = match &p.values {
                Values::Grid { start, stop, .. } => vec![(*start).into(), (*stop).into()],
                Values::List(v) => v.clone(),
            };
            for v in &ends {
                base.with_values(&[(&p.path, v)])
                    .map_err(|e| bad(e.to_string()))?;
            }
            if let (Values::Grid { .. }, Sampling::Grid) = (&p.values, sampling) {
                for k in 0..p.len().min(MAX_POINTS) {
                    convert(&leaf, &p.value(k))
                        .map_err(|m| bad(format!("{}: value {k}: {m}", p.path)))?;
                }
            }
            if let (Values::Grid { start, stop, .. }, Sampling::Random { .. }) =
                (&p.values, sampling)
                && matches!(leaf, toml::Value::Integer(_))
                && start < stop
            {
                return Err(bad(format!(
                    "{}: an integer; --random draws real numbers from a range (give a list a,b,c)",
                    p.path
                )));
            }
        }
        let nc = controllers.len();
        let too_many = || {
            Error::input(
                "--param",
                format!("more than {MAX_POINTS} points (grid product × controllers)"),
            )
        };
        let mut points = Vec::new();
        match sampling {
            Sampling::Grid => {
                let total = params
                    .iter()
                    .try_fold(nc, |acc, p| acc.checked_mul(p.len()))
                    .filter(|&t| t <= MAX_POINTS)
                    .ok_or_else(too_many)?;
                points.reserve(total);
                for index in 0..total {
                    let mut rest = index / nc;
                    let mut values = vec![ParamValue::Bool(false); params.len()];
                    for (d, p) in params.iter().enumerate().rev() {
                        values[d] = p.value(rest % p.len());
                        rest /= p.len();
                    }
                    let controller = controllers[index % nc];
                    points.push(Point {
                        index,
                        values,
                        controller,
                    });
                }
            }
            Sampling::Random { n, seed } => {
                if n == 0 {
                    return Err(Error::input("--random", "N must be at least 1"));
                }
                if n.checked_mul(nc).is_none_or(|t| t > MAX_POINTS) {
                    return Err(too_many());
                }
                let lhs = latin_hypercube(n, params.len(), seed);
                for (s, x) in lhs.iter().enumerate() {
                    let values: Vec<ParamValue> =
                        params.iter().zip(x).map(|(p, &x)| p.at(x)).collect();
                    for (c, &controller) in controllers.iter().enumerate() {
                        points.push(Point {
                            index: s * nc + c,
                            values: values.clone(),
                            controller,
                        });
                    }
                }
            }
        }
        Ok(Plan {
            params,
            controllers,
            points,
        })
    }

    /// The points of one shard, in index order.
    pub fn shard(&self, shard: Shard) -> impl Iterator<Item = &Point> {
        self.points.iter().filter(move |p| shard.contains(p.index))
    }

    /// `(path, value)` pairs of a point, for [`Scenario::with_values`].
    pub fn assignments<'a>(&'a self, point: &'a Point) -> Vec<(&'a str, &'a ParamValue)> {
        self.params
            .iter()
            .map(|p| p.path.as_str())
            .zip(point.values.iter())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(specs: &[&str], s: Sampling, c: &[Controller]) -> Result<Plan> {
        let params = specs
            .iter()
            .map(|s| Param::parse(s))
            .collect::<Result<Vec<_>>>()?;
        Plan::new(&Scenario::paper(), params, s, c.to_vec())
    }

    #[test]
    fn specs_parse_and_malformed_ones_name_the_flag() {
        let p = Param::parse("control.zmp_pid.kp.2.max=0:1:5").unwrap();
        assert_eq!(p.path, "control.zmp_pid.kp.2.max");
        let v: Vec<_> = (0..5).map(|k| p.value(k)).collect();
        assert_eq!(v, [0.0, 0.25, 0.5, 0.75, 1.0].map(ParamValue::Float));
        let l = Param::parse("control.local=pid, fuzzy").unwrap();
        assert_eq!(l.values, Values::List(vec!["pid".into(), "fuzzy".into()]));
        assert_eq!(Param::parse("a.b=2").unwrap().value(0), ParamValue::Int(2));
        for bad in [
            "nopath",
            "a.b=1:2:0",
            "a.b=2:1:3",
            "a.b=1:2",
            "a.b=x:2:3",
            "a.b=",
            "a.b=1,,2",
            "=1",
        ] {
            let e = Param::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with("--param"), "{bad}: {e}");
        }
        let p = Param::parse("body.mass_kg=70:70:1").unwrap();
        assert_eq!(p.value(0), ParamValue::Float(70.0));
    }

    #[test]
    fn the_grid_is_the_product_first_slowest_controllers_fastest() {
        let c = [Controller::Pid, Controller::Fuzzy];
        let p = plan(
            &["body.mass_kg=70:80:3", "control.zone_mm=4,5"],
            Sampling::Grid,
            &c,
        )
        .unwrap();
        assert_eq!(p.points.len(), 12);
        let f = |x: f64| ParamValue::Float(x);
        assert_eq!(p.points[0].values, [f(70.0), ParamValue::Int(4)]);
        assert_eq!(p.points[1].controller, Controller::Fuzzy);
        assert_eq!(p.points[2].values, [f(70.0), ParamValue::Int(5)]);
        assert_eq!(p.points[4].values, [f(75.0), ParamValue::Int(4)]);
        assert_eq!(p.points[11].values, [f(80.0), ParamValue::Int(5)]);
        assert!(p.points.iter().enumerate().all(|(i, q)| q.index == i));
        // No parameter: one point per controller, the base scenario.
        assert_eq!(plan(&[], Sampling::Grid, &c).unwrap().points.len(), 2);
    }

    #[test]
    fn values_are_checked_against_the_scenario() {
        let c = [Controller::Pid];
        let e = plan(&["body.mass=70:80:3"], Sampling::Grid, &c)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("--param") && e.contains("body.mass_kg"),
            "{e}"
        );
        let e = plan(&["control.zone_mm=-1,5"], Sampling::Grid, &c)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("--param") && e.contains("control.zone_mm"),
            "{e}"
        );
        let e = plan(&["timing.substeps=1:2:3"], Sampling::Grid, &c).unwrap_err();
        assert!(e.to_string().contains("integer"), "{e}");
        let r = Sampling::Random { n: 4, seed: 1 };
        assert!(plan(&["timing.substeps=1:2:3"], r, &c).is_err());
        let e = plan(&["body.mass_kg=1,2", "body.mass_kg=3"], Sampling::Grid, &c).unwrap_err();
        assert!(e.to_string().contains("twice"));
        assert!(plan(&[], Sampling::Grid, &[]).is_err());
        let c = parse_controllers("pid, Fuzzy,baseline").unwrap();
        assert_eq!(
            c,
            [Controller::Pid, Controller::Fuzzy, Controller::Baseline]
        );
        let e = parse_controllers("pid,pd").unwrap_err().to_string();
        assert!(
            e.starts_with("--controllers: unknown controller `pd`"),
            "{e}"
        );
        let e = plan(
            &["body.mass_kg=1:2:100000", "control.zone_mm=3:5:1000"],
            Sampling::Grid,
            &c,
        );
        assert!(e.unwrap_err().to_string().contains("more than"));
    }

    #[test]
    fn the_latin_hypercube_uses_every_stratum_once_per_dimension() {
        for (n, dims, seed) in [(1, 2, 0), (10, 3, 7), (97, 4, 12345)] {
            let x = latin_hypercube(n, dims, seed);
            assert_eq!(x.len(), n);
            for d in 0..dims {
                let mut seen = vec![0usize; n];
                for s in &x {
                    assert!((0.0..1.0).contains(&s[d]));
                    seen[(s[d] * n as f64) as usize] += 1;
                }
                assert!(seen.iter().all(|&k| k == 1), "n {n} dim {d}: {seen:?}");
            }
            assert_eq!(latin_hypercube(n, dims, seed), x, "reproducible");
        }
        assert_ne!(latin_hypercube(10, 2, 1), latin_hypercube(10, 2, 2));
        let c = [Controller::Pid, Controller::Baseline];
        let r = Sampling::Random { n: 8, seed: 3 };
        let p = plan(&["body.mass_kg=60:90:2", "control.zone_mm=3:6:2"], r, &c).unwrap();
        assert_eq!(p.points.len(), 16);
        assert_eq!(p.points[0].values, p.points[1].values);
        let mut strata: Vec<usize> = p
            .points
            .iter()
            .step_by(2)
            .map(|q| match q.values[0] {
                ParamValue::Float(m) => ((m - 60.0) / 30.0 * 8.0) as usize,
                _ => usize::MAX,
            })
            .collect();
        strata.sort();
        assert_eq!(strata, (0..8).collect::<Vec<_>>());
    }

    #[test]
    fn shards_partition_the_points() {
        let c = [Controller::Pid];
        let p = plan(&["control.zone_mm=3:6:11"], Sampling::Grid, &c).unwrap();
        for n in 1..5 {
            let mut all: Vec<usize> = (0..n)
                .flat_map(|i| {
                    p.shard(Shard { index: i, count: n })
                        .map(|q| q.index)
                        .collect::<Vec<_>>()
                })
                .collect();
            all.sort();
            assert_eq!(all, (0..11).collect::<Vec<_>>(), "{n} shards");
        }
        assert_eq!(Shard::parse("1/3").unwrap(), Shard { index: 1, count: 3 });
        for bad in ["3/3", "0/0", "1", "a/2", "-1/2"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with("--shard"), "{bad}: {e}");
        }
    }
}
