//! Planform files: any bytes (read as UTF-8, invalid sequences replaced) through
//! `Planform::parse` in RON and in JSON. The parse is the serde schema only (unknown,
//! missing and mistyped fields); the content checks run in `asero_wing::build`, which is
//! not fuzzed here (it builds the lattice and the beam's modes: slow, and allocating by
//! design). It must return `Ok` or `Err`, never panic; an accepted planform must also
//! serialize to both formats, and its text in its own format read back and write the
//! same text (compared as text: RON reads NaN, which is unequal to itself).
#![no_main]

use asero_model::Format;
use asero_wing::Planform;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    for format in [Format::Ron, Format::Json] {
        if let Ok(p) = Planform::parse(&text, format) {
            let _ = p.to_string_as(Format::Ron);
            let _ = p.to_string_as(Format::Json);
            let again = p.to_string_as(format);
            let back = Planform::parse(&again, format).expect("a planform's own text reads back");
            assert_eq!(back.to_string_as(format), again, "{format:?} round trip");
        }
    }
});
