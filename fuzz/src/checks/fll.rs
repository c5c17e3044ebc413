//! fuzzylite `.fll` files (`fuzzy::fll::from_fll_str`, then `Fis::validate` as `Fis::load`
//! runs it).

use super::{names_file, one_line, text};
use halfstep::fuzzy::fll;

/// The file name the target reads its input as.
pub const FILE: &str = "fuzz.fll";

/// Parses `data` as `.fll`: an error is `fuzz.fll:LINE: …`; a system that validates is written
/// by `to_fll_string` and read again to the same system, and keeps [`super::fis::system_ok`].
pub fn check(data: &[u8]) {
    let text = text(data);
    let fis = match fll::from_fll_str(&text, FILE) {
        Err(e) => return names_file(&e.to_string(), FILE, &text, true),
        Ok(f) => f,
    };
    if let Err(e) = fis.validate() {
        return one_line(&format!("{FILE}: {e}"));
    }
    let written = fll::to_fll_string(&fis)
        .unwrap_or_else(|e| panic!("a system read from .fll cannot be written as .fll: {e}"));
    let back = fll::from_fll_str(&written, "round-trip.fll")
        .unwrap_or_else(|e| panic!("to_fll_string's text does not read back: {e}\n{written}"));
    super::fis::same(&back, &fis, &written);
    super::fis::system_ok(&fis);
}
