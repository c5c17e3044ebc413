//! The workbench's environment: every `HALFSTEP_*` variable it reads, read once at start-up
//! into [`Options`] (the window layer passes the values on; nothing else reads the
//! environment).

use std::ffi::OsString;
use std::path::PathBuf;

/// The central tab the smoke mode scrubs (`HALFSTEP_SMOKE_TAB`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SmokeTab {
    /// `3d` (or anything not listed): the 3D view.
    View3d,
    /// `plots`: the plots.
    Plots,
    /// `fuzzy`: the fuzzy editor.
    Fuzzy,
    /// `cycle`: a new central tab every 20 frames.
    Cycle,
}

/// What the environment asks of the workbench. Flags are on when the variable is set (to
/// anything); numbers that do not parse count as unset.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// `HALFSTEP_CONFIG_DIR`: where the settings and the recovery file go; unset:
    /// `$XDG_CONFIG_HOME/halfstep`, else `~/.config/halfstep` (None when neither is known).
    pub config_dir: Option<PathBuf>,
    /// `HALFSTEP_SMOKE_FRAMES=N`: smoke mode: paint N frames scrubbing one sample each, print
    /// the frame statistics and quit.
    pub smoke_frames: Option<usize>,
    /// `HALFSTEP_SMOKE_TAB=plots|fuzzy|3d|cycle`: the tab the smoke mode shows.
    pub smoke_tab: Option<SmokeTab>,
    /// `HALFSTEP_SMOKE_DRAG`: smoke mode drags a membership function of the fuzzy system every
    /// frame instead of scrubbing (200 frames unless `HALFSTEP_SMOKE_FRAMES` says), then
    /// reports how long the last drag step's recording took to reach the screen.
    pub smoke_drag: bool,
    /// `HALFSTEP_SMOKE_IDLE_S=S`: after the smoke frames, stay idle S seconds and report the
    /// frames painted and the CPU time used meanwhile (should be none).
    pub smoke_idle_s: Option<f64>,
    /// `HALFSTEP_NO_VSYNC`: present without waiting for vertical sync.
    pub no_vsync: bool,
    /// `HALFSTEP_MSAA=N`: multisampling of the 3D view (default 4 on a GPU, 1 on a CPU adapter).
    pub msaa: Option<u32>,
    /// `HALFSTEP_FEATHER`: keep egui's anti-aliasing feathering on a CPU adapter (off there by
    /// default: it triples the plots' triangles).
    pub feather: bool,
    /// `HALFSTEP_FRAME_PROF`: wait for the device after each pass and print each frame's parts
    /// (ui, tessellation, 3D, egui pass, present); slower.
    pub frame_prof: bool,
    /// `HALFSTEP_FRAME_LOG`: print every frame's time.
    pub frame_log: bool,
    /// `HALFSTEP_FRAME_STATS`: collect frame times and print their statistics at exit (always
    /// on in smoke mode).
    pub frame_stats: bool,
    /// `HALFSTEP_NO_DIALOG`: never open a file dialog (Open/Save/Export need a typed path).
    pub no_dialog: bool,
}

impl Options {
    /// The options of this process's environment.
    pub fn from_env() -> Options {
        Options::from_lookup(|k| std::env::var_os(k))
    }

    /// The options from `var` (a variable's value by name, None when unset).
    pub fn from_lookup(var: impl Fn(&str) -> Option<OsString>) -> Options {
        let text = |k: &str| var(k).map(|v| v.to_string_lossy().into_owned());
        let config_dir = var("HALFSTEP_CONFIG_DIR")
            .map(PathBuf::from)
            .or_else(|| var("XDG_CONFIG_HOME").map(|d| PathBuf::from(d).join("halfstep")))
            .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".config").join("halfstep")));
        Options {
            config_dir,
            smoke_frames: text("HALFSTEP_SMOKE_FRAMES").and_then(|s| s.parse().ok()),
            smoke_tab: text("HALFSTEP_SMOKE_TAB").map(|t| match t.as_str() {
                "plots" => SmokeTab::Plots,
                "fuzzy" => SmokeTab::Fuzzy,
                "cycle" => SmokeTab::Cycle,
                _ => SmokeTab::View3d,
            }),
            smoke_drag: var("HALFSTEP_SMOKE_DRAG").is_some(),
            smoke_idle_s: text("HALFSTEP_SMOKE_IDLE_S").and_then(|s| s.parse().ok()),
            no_vsync: var("HALFSTEP_NO_VSYNC").is_some(),
            msaa: text("HALFSTEP_MSAA").and_then(|s| s.parse().ok()),
            feather: var("HALFSTEP_FEATHER").is_some(),
            frame_prof: var("HALFSTEP_FRAME_PROF").is_some(),
            frame_log: var("HALFSTEP_FRAME_LOG").is_some(),
            frame_stats: var("HALFSTEP_FRAME_STATS").is_some(),
            no_dialog: var("HALFSTEP_NO_DIALOG").is_some(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_each_variable_and_ignores_what_does_not_parse() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                pairs
                    .iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| OsString::from(*v))
            }
        };
        let none = Options::from_lookup(env(&[]));
        assert_eq!(none, Options::default());
        let o = Options::from_lookup(env(&[
            ("HALFSTEP_CONFIG_DIR", "/tmp/c"),
            ("XDG_CONFIG_HOME", "/x"),
            ("HALFSTEP_SMOKE_FRAMES", "40"),
            ("HALFSTEP_SMOKE_TAB", "cycle"),
            ("HALFSTEP_SMOKE_IDLE_S", "1.5"),
            ("HALFSTEP_NO_VSYNC", ""),
            ("HALFSTEP_MSAA", "four"),
            ("HALFSTEP_FRAME_LOG", "1"),
            ("HALFSTEP_SMOKE_DRAG", ""),
        ]));
        assert_eq!(o.config_dir, Some(PathBuf::from("/tmp/c")));
        assert_eq!(o.smoke_frames, Some(40));
        assert_eq!(o.smoke_tab, Some(SmokeTab::Cycle));
        assert_eq!(o.smoke_idle_s, Some(1.5));
        assert!(o.no_vsync && o.frame_log && o.smoke_drag && !o.frame_prof && !o.feather);
        assert_eq!(o.msaa, None, "a number that does not parse is unset");
        let x = Options::from_lookup(env(&[("XDG_CONFIG_HOME", "/x"), ("HOME", "/h")]));
        assert_eq!(x.config_dir, Some(PathBuf::from("/x/halfstep")));
        let h = Options::from_lookup(env(&[("HOME", "/h")]));
        assert_eq!(h.config_dir, Some(PathBuf::from("/h/.config/halfstep")));
    }
}
