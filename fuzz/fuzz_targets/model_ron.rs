//! Model files in RON: any bytes (read as UTF-8, invalid sequences replaced) through
//! `Model::from_str_as(text, Format::Ron)`, which parses and validates. It must return
//! `Ok` or `Err`, never panic, hang or exhaust memory; a model it accepts must also
//! write itself in both formats and read back from either as the same model (the CLI
//! writes models it has read: `build --out`, `import-op4 --out`).
#![no_main]

use asero_model::{Format, Model};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(model) = Model::from_str_as(&text, Format::Ron) {
        for format in [Format::Ron, Format::Json] {
            let back =
                Model::from_str_as(&model.to_string_as(format), format).expect("a valid model's text reads back");
            assert_eq!(back, model, "{format:?} round trip");
        }
    }
});
