//! The workbench's settings file (`workbench.json` in the config folder), read by
//! `workbench::files::parse_settings`. The workbench is behind the `gui` feature, so this
//! module compiles the very file that holds the parse, `src/workbench/files/settings.rs`,
//! against a copy of the one workbench type it names (`Tab`); the stable test checks that the
//! copy spells the tabs as the real `Tab` does and that both parses agree.

pub use halfstep::scene::BodyStyle;

/// `workbench::Tab` as the settings file spells it (a copy: the real one is behind `gui`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Tab {
    /// The 3D view.
    View3d,
    /// Time plots.
    Plots,
    /// The fuzzy editor.
    Fuzzy,
}

/// The tabs of the copy, in the real `Tab::ALL` order.
pub const ALL: [Tab; 3] = [Tab::View3d, Tab::Plots, Tab::Fuzzy];

/// `src/workbench/files/settings.rs`, compiled here.
#[allow(dead_code)]
#[path = "../../../src/workbench/files/settings.rs"]
pub mod parse;

/// The settings as the workbench writes them (`App::save_settings`: pretty JSON).
pub fn written(s: &parse::Settings) -> String {
    serde_json::to_string_pretty(s).expect("settings serialise")
}

/// Parses `data` as the settings file: never fails, each warning is one line; what was read,
/// written as the workbench writes it and read again, gives no warning and the same text.
pub fn check(data: &[u8]) {
    let text = super::text(data);
    let (s, warnings) = parse::parse_settings(&text);
    for w in &warnings {
        super::one_line(w);
    }
    let w1 = written(&s);
    let (back, again) = parse::parse_settings(&w1);
    assert!(
        again.is_empty(),
        "the written settings warn {again:?}:\n{w1}"
    );
    assert_eq!(written(&back), w1, "round trip changed the settings");
}
