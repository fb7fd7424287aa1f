//! Binary OUTPUT4 and the encoding detection: any bytes through
//! `asero_io::op4::read_binary` (either byte order) and through `asero_io::op4::read`
//! (which detects binary or ASCII, as `asero import-op4` does). Each must return `Ok` or
//! `Err`, never panic, hang or allocate beyond what the file's size justifies
//! (`docs/op4.md`, limits); what they return is checked and imported as a model
//! (`asero_fuzz::check_and_import`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let binary = asero_io::op4::read_binary(data);
    if let Ok(matrices) = &binary {
        asero_fuzz::check_and_import(matrices);
    }
    let detected = asero_io::op4::read(data);
    // A file that starts with a binary header record is read the same way by both
    // (compared as printed: an error for a NaN entry holds the NaN, unequal to itself).
    if asero_io::op4::detect_encoding(data) != asero_io::op4::Encoding::Ascii {
        assert_eq!(format!("{binary:?}"), format!("{detected:?}"), "read and read_binary agree on a binary file");
    } else if let Ok(matrices) = &detected {
        asero_fuzz::check_and_import(matrices);
    }
});
