//! The window's smoke modes (no user needed; CI and `scripts/bench_workbench_frames.sh`):
//! `HALFSTEP_SMOKE_FRAMES=N` paints N frames scrubbing one sample each (optionally cycling the
//! tabs), `HALFSTEP_SMOKE_DRAG` instead drags a membership function of the fuzzy system every
//! frame (issue 20 item 3) and then measures how long the last drag step's recording takes to
//! reach the screen; `HALFSTEP_SMOKE_IDLE_S` then stays idle and counts frames and CPU time.

use super::options::{Options, SmokeTab};
use super::{App, Tab};
use std::time::{Duration, Instant};

/// The idle measurement: after `settle`, frames and process CPU time until `end`.
struct IdleProbe {
    settle: Instant,
    end: Instant,
    start: Option<(usize, Option<f64>)>,
}

/// CPU time of this process (all threads), s, from /proc/self/stat (Linux; 100 ticks/s).
fn process_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// The drag: the system it started from, and the last drag step's time.
struct Drag {
    base: crate::fuzzy::Fis,
    frame: usize,
    last_edit: Option<Instant>,
    /// Answers shown during the drag (each a newer recording on screen).
    answers: usize,
    /// Re-simulation times of those answers, ms.
    sim_ms: Vec<f64>,
    /// After the last frame: waiting for the last drag step's recording.
    waiting: bool,
}

/// What the frame loop does after [`Smoke::before_frame`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// Paint the frame.
    Paint,
    /// Paint nothing more this frame.
    Skip,
    /// Quit.
    Exit,
}

/// The smoke modes' state.
pub struct Smoke {
    left: Option<usize>,
    tab: Option<SmokeTab>,
    idle_s: Option<f64>,
    idle: Option<IdleProbe>,
    drag: Option<Drag>,
}

impl Smoke {
    /// From the options; sets the tab the mode shows.
    pub fn new(opts: &Options, app: &mut App) -> Smoke {
        if let Some(t) = opts.smoke_tab {
            app.tab = match t {
                SmokeTab::Plots => Tab::Plots,
                SmokeTab::Fuzzy => Tab::Fuzzy,
                SmokeTab::View3d | SmokeTab::Cycle => Tab::View3d,
            };
        }
        let drag = match (opts.smoke_drag, app.fis()) {
            (true, Ok(base)) => {
                if opts.smoke_tab.is_none() {
                    app.tab = Tab::Fuzzy;
                }
                Some(Drag {
                    base,
                    frame: 0,
                    last_edit: None,
                    answers: 0,
                    sim_ms: Vec::new(),
                    waiting: false,
                })
            }
            _ => None,
        };
        Smoke {
            left: opts.smoke_frames.or(drag.as_ref().map(|_| 200)),
            tab: opts.smoke_tab,
            idle_s: opts.smoke_idle_s,
            idle: None,
            drag,
        }
    }

    /// A smoke mode paints frames continuously now (and collects their times). The drag's
    /// wait for its last recording does not: the worker's wake-up asks for that frame, as it
    /// does after a user's drag.
    pub fn active(&self) -> bool {
        self.left.is_some()
    }

    /// Before a frame: one scrub or drag step; true `polled` when this frame shows a new
    /// recording. After the last frame: the idle probe, the drag's wait, or the exit.
    pub fn before_frame(&mut self, app: &mut App, polled: bool) -> Step {
        if let Some(d) = &mut self.drag
            && polled
        {
            d.answers += 1;
            d.sim_ms.push(app.last_sim_ms);
        }
        let Some(left) = &mut self.left else {
            return Step::Paint;
        };
        if let Some(d) = &mut self.drag {
            // Drag the second set of the first input back and forth (0.2 % of the range per
            // frame, a period of 60 frames), through the editor's own entry point.
            let mut f = d.base.clone();
            let [lo, hi] = f.inputs[0].range;
            let k = d.frame as f64;
            let amp = 0.02 * (hi - lo);
            if let Some(mf) = f.inputs[0].mfs.get_mut(1)
                && let Some(p) = mf.params.first_mut()
            {
                *p += amp * (2.0 * std::f64::consts::PI * k / 60.0).sin();
            }
            d.frame += 1;
            app.set_fis(&f, true);
            d.last_edit = Some(Instant::now());
        } else {
            let n = app.len().max(1);
            app.set_cursor((app.cursor + 1) % n);
            // HALFSTEP_SMOKE_TAB=cycle: a new central tab every 20 frames (first-show costs too).
            if self.tab == Some(SmokeTab::Cycle) && *left % 20 == 0 {
                let k = Tab::ALL.iter().position(|t| *t == app.tab).unwrap_or(0);
                app.tab = Tab::ALL[(k + 1) % Tab::ALL.len()];
            }
        }
        if *left == 0 {
            self.left = None;
            if let Some(d) = &mut self.drag {
                app.end_gesture();
                d.waiting = true;
                return Step::Paint;
            }
            return self.finish();
        }
        *left -= 1;
        Step::Paint
    }

    /// After a painted frame: in the drag's wait, once the last drag step's recording is on
    /// screen, reports and finishes.
    pub fn after_frame(&mut self, app: &App) -> Step {
        let Some(d) = &mut self.drag else {
            return Step::Paint;
        };
        if !d.waiting || app.sim_pending() {
            return Step::Paint;
        }
        let latency = d.last_edit.map_or(0.0, |t| t.elapsed().as_secs_f64() * 1e3);
        let mut sims = d.sim_ms.clone();
        sims.sort_by(f64::total_cmp);
        let med = sims.get(sims.len() / 2).copied().unwrap_or(0.0);
        eprintln!(
            "halfstep: drag: {} drag steps, {} recordings shown meanwhile; re-simulation median {med:.1} ms, last {:.1} ms; last drag step -> its recording on screen {latency:.1} ms ({:.2}x the last re-simulation)",
            d.frame,
            d.answers,
            app.last_sim_ms,
            latency / app.last_sim_ms.max(1e-9)
        );
        d.waiting = false;
        self.drag = None;
        self.finish()
    }

    fn finish(&mut self) -> Step {
        match self.idle_s {
            Some(idle) => {
                let settle = Instant::now() + Duration::from_millis(500);
                self.idle = Some(IdleProbe {
                    settle,
                    end: settle + Duration::from_secs_f64(idle),
                    start: None,
                });
                Step::Skip
            }
            None => Step::Exit,
        }
    }

    /// The idle probe's next deadline (None: none running); `Exit` after its report.
    pub fn probe(&mut self, paints: usize) -> (Option<Instant>, Step) {
        let Some(p) = self.idle.as_mut() else {
            return (None, Step::Paint);
        };
        let now = Instant::now();
        if p.start.is_none() && now >= p.settle {
            p.start = Some((paints, process_cpu_s()));
        }
        if now >= p.end {
            let (f0, c0) = p.start.unwrap_or((paints, None));
            let secs = (p.end - p.settle).as_secs_f64();
            let cpu = match (c0, process_cpu_s()) {
                (Some(a), Some(b)) => format!("{:.0} ms", (b - a) * 1e3),
                _ => "unknown".into(),
            };
            eprintln!(
                "halfstep: idle {secs:.1} s: {} frames painted, CPU {cpu}",
                paints - f0
            );
            self.idle = None;
            return (None, Step::Exit);
        }
        (
            Some(if p.start.is_none() { p.settle } else { p.end }),
            Step::Paint,
        )
    }
}
