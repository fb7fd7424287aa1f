//! ASCII OUTPUT4: any bytes (read as UTF-8, invalid sequences replaced) through
//! `asero_io::op4::read_ascii`. It must return `Ok` or `Err`, never panic, hang or
//! allocate beyond what the text's size justifies (`docs/op4.md`, limits); what it
//! returns is checked and imported as a model (`asero_fuzz::check_and_import`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(matrices) = asero_io::op4::read_ascii(&text) {
        asero_fuzz::check_and_import(&matrices);
    }
});
