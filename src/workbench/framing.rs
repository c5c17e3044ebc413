//! The 3D view's default framing: a camera preset aimed and zoomed so that everything the view
//! shows stays in the picture over the whole half-step (a walk: the whole walk, in the world) — the reference and both regulators'
//! runs (and the previous run, when it is shown), at every time, not only at the first sample.
//! The camera follows it until the user orbits, pans or zooms; a preset button returns to it.

use super::App;
use crate::dynamics::Data;
use crate::scene::{BodyStyle, Bounds, Camera, SceneInput, View};

/// Samples of a run the framing looks at, evenly spaced, the first and the last included.
pub const FRAMING_SAMPLES: usize = 16;

/// What the cached framing was computed for: the viewport's aspect (its bits), the preset, and
/// how the previous run is shown.
type Key = (u64, View, bool, BodyStyle);

/// How the 3D view's camera is chosen: a preset framed on the whole run, or the user's.
#[derive(Clone, Debug)]
pub struct Framing {
    /// The preset the camera starts from.
    pub view: View,
    /// The camera follows the default framing (true until the user orbits, pans or zooms).
    pub auto: bool,
    /// The last framed camera and what it was computed for (dropped by a re-simulation).
    cache: Option<(Key, Camera)>,
}

impl Default for Framing {
    fn default() -> Self {
        Self {
            view: View::Perspective,
            auto: true,
            cache: None,
        }
    }
}

impl Framing {
    /// Forgets the cached camera (the runs changed).
    pub fn invalidate(&mut self) {
        self.cache = None;
    }
    /// Returns to the default framing from preset `view`.
    pub fn choose(&mut self, view: View) {
        self.view = view;
        self.auto = true;
    }
}

impl App {
    /// Bounds of what the 3D view shows over the whole run: the run's actual and reference
    /// bodies, soles, traces and CoM, the other regulator's run, and the previous run when it
    /// is shown, at [`FRAMING_SAMPLES`] samples of each. Empty with no run.
    pub fn view_bounds(&self) -> Bounds {
        let mut b = Bounds::empty();
        let zone = self.scenario.control.zone_mm;
        let mut input = SceneInput::default();
        let ghost = self
            .ghost
            .as_ref()
            .filter(|_| self.show_ghost && self.ghost_style != BodyStyle::Hidden);
        for (k, r) in [self.run.as_ref(), self.other.as_ref(), ghost]
            .into_iter()
            .enumerate()
        {
            let Some(r) = r.filter(|r| !r.rec.is_empty()) else {
                continue;
            };
            let mut data = Data::new(&r.model);
            let n = r.rec.len();
            // A walk: as many samples per half-step as a single half-step has.
            let m = FRAMING_SAMPLES * r.rec.steps.len().max(1);
            for s in 0..m {
                let i = s * (n - 1) / (m - 1);
                crate::pose::scene_input_into(&r.model, &mut data, &r.rec, i, zone, &mut input);
                if k == 2 {
                    // The previous run: its actual body, as the view draws it.
                    input.reference_style = BodyStyle::Hidden;
                }
                b.extend_input(&input);
            }
            input.reference_style = SceneInput::default().reference_style;
        }
        b
    }

    /// The default camera for a viewport of aspect `width / height`: the chosen preset framed
    /// on [`App::view_bounds`] (the bare preset when there is no run).
    pub fn framed_camera(&self, aspect: f64) -> Camera {
        Camera::framed(self.framing.view, &self.view_bounds(), aspect)
    }

    /// While the camera follows the default framing, sets it for a viewport of aspect
    /// `width / height` (cached until the runs, the aspect or the preset change). True when the
    /// camera changed.
    pub fn apply_framing(&mut self, aspect: f64) -> bool {
        if !self.framing.auto {
            return false;
        }
        let key = (
            aspect.to_bits(),
            self.framing.view,
            self.show_ghost,
            self.ghost_style,
        );
        let cam = match self.framing.cache {
            Some((k, c)) if k == key => c,
            _ => {
                let c = self.framed_camera(aspect);
                self.framing.cache = Some((key, c));
                c
            }
        };
        let changed = cam != self.camera;
        self.camera = cam;
        changed
    }

    /// The camera of a `w × h` screenshot: the default framing for that size while the view
    /// follows it, else the user's camera.
    pub fn shot_camera(&self, w: u32, h: u32) -> Camera {
        if self.framing.auto {
            self.framed_camera(f64::from(w) / f64::from(h.max(1)))
        } else {
            self.camera
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bounds_cover_the_body_at_every_sample_and_follow_the_user() {
        let mut app = App::paper();
        let b = app.view_bounds();
        assert!(!b.is_empty());
        // Every sample's body (not only those the framing looked at) lies in the bounds, to the
        // few millimetres a body moves between two of them.
        let run = app.run.as_ref().unwrap();
        let mut data = Data::new(&run.model);
        let mut input = SceneInput::default();
        for i in 0..run.rec.len() {
            crate::pose::scene_input_into(&run.model, &mut data, &run.rec, i, 5.0, &mut input);
            let s = Bounds::of_input(&input);
            for k in 0..3 {
                assert!(
                    s.min[k] >= b.min[k] - 0.02 && s.max[k] <= b.max[k] + 0.02,
                    "{i}"
                );
            }
        }
        // Framing sets the camera once; a user's orbit stops it, a preset restores it.
        assert!(app.apply_framing(0.8));
        assert!(!app.apply_framing(0.8), "cached and unchanged");
        assert_eq!(app.camera, app.framed_camera(0.8));
        assert_ne!(app.camera, Camera::preset(View::Perspective));
        app.framing.auto = false;
        app.camera.orbit(0.3, 0.0);
        let moved = app.camera;
        assert!(!app.apply_framing(0.8));
        assert_eq!(app.camera, moved);
        assert_eq!(app.shot_camera(640, 480), moved);
        app.framing.choose(View::Sagittal);
        assert!(app.apply_framing(0.8));
        assert_eq!(app.camera, Camera::framed(View::Sagittal, &b, 0.8));
        assert_eq!(app.shot_camera(640, 480), app.framed_camera(640.0 / 480.0));
    }
}
