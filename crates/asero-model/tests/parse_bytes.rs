//! Byte-level robustness of the model parsers, the stable-toolchain companion of the
//! `model_ron` and `model_json` fuzz targets (`docs/fuzzing.md`): arbitrary bytes, and the
//! fixtures with bytes flipped, inserted and deleted, through
//! `Model::from_str_as(text, format)` (parse and validate) must give `Ok` or `Err`, never
//! a panic. A model that is accepted must also serialize and read back as itself.

use asero_model::{Format, Model};
use proptest::prelude::*;

/// The model fixtures the mutations start from, with their formats.
const FIXTURES: [(&[u8], Format); 7] = [
    (include_bytes!("../../../fixtures/two-mode-example.ron"), Format::Ron),
    (include_bytes!("../../../fixtures/two-mode-example.json"), Format::Json),
    (include_bytes!("../../../fixtures/typical-section-2dof.ron"), Format::Ron),
    (include_bytes!("../../../fixtures/typical-section-ase.ron"), Format::Ron),
    (include_bytes!("../../../fixtures/typical-section-ase.json"), Format::Json),
    (include_bytes!("../../../fixtures/invalid/unstable-actuator.ron"), Format::Ron),
    (include_bytes!("../../../fixtures/invalid/unknown-sensor-kind.json"), Format::Json),
];

/// One change to a file's bytes; positions are taken modulo the length.
#[derive(Clone, Debug)]
enum Edit {
    /// XOR a byte with a mask.
    Flip(usize, u8),
    /// Insert a byte.
    Insert(usize, u8),
    /// Delete a byte.
    Delete(usize),
}

/// Bytes that matter to RON and JSON, so that insertions make near-valid text more often
/// than uniform bytes would; any byte can still come.
fn byte() -> impl Strategy<Value = u8> {
    prop_oneof![any::<u8>(), prop::sample::select(b"[](){},:\"-+.eE0123456789 \nNaNinf/*".to_vec())]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1u8..).prop_map(|(p, m)| Edit::Flip(p, m)),
        (any::<usize>(), byte()).prop_map(|(p, b)| Edit::Insert(p, b)),
        any::<usize>().prop_map(Edit::Delete),
    ]
}

fn apply(bytes: &mut Vec<u8>, edits: &[Edit]) {
    for e in edits {
        let len = bytes.len();
        match *e {
            Edit::Flip(p, m) if len > 0 => bytes[p % len] ^= m,
            Edit::Insert(p, b) => bytes.insert(p % (len + 1), b),
            Edit::Delete(p) if len > 0 => {
                bytes.remove(p % len);
            }
            _ => {}
        }
    }
}

/// Parses `bytes` as text (invalid UTF-8 replaced, as a caller reading a file lossily
/// would) in `format`. Returning at all is the property; an accepted model must also read
/// back from its own serialization in both formats as the same model (the CLI writes
/// models it has read: `build --out`, `import-op4 --out`).
fn parse_returns(bytes: &[u8], format: Format) {
    let text = String::from_utf8_lossy(bytes);
    if let Ok(m) = Model::from_str_as(&text, format) {
        for f in [Format::Ron, Format::Json] {
            let back = Model::from_str_as(&m.to_string_as(f), f).expect("a valid model's own text reads back");
            assert_eq!(back, m, "{f:?} round trip");
        }
    }
}

/// The mutations start from the fixtures as they are: the valid ones parse.
#[test]
fn the_fixtures_the_mutations_start_from_parse_as_expected() {
    for (i, (bytes, format)) in FIXTURES.iter().enumerate() {
        let result = Model::from_str_as(std::str::from_utf8(bytes).unwrap(), *format);
        // The last two are fixtures/invalid/: they fail validation or the schema.
        assert_eq!(result.is_ok(), i < 5, "fixture {i}: {result:?}");
    }
}

proptest! {
    // 2048 cases each: a mutated fixture parses (or fails) in well under a millisecond in
    // a debug build, so each property takes a fraction of a second and CI stays fast; the
    // fuzz targets run millions of inputs for the same property.
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// Arbitrary bytes, in both formats.
    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        parse_returns(&bytes, Format::Ron);
        parse_returns(&bytes, Format::Json);
    }

    /// A fixture with 1 to 8 bytes flipped, inserted or deleted, in its own format.
    #[test]
    fn mutated_fixtures_never_panic(
        which in 0..FIXTURES.len(),
        edits in prop::collection::vec(edit(), 1..8),
    ) {
        let (fixture, format) = FIXTURES[which];
        let mut bytes = fixture.to_vec();
        apply(&mut bytes, &edits);
        parse_returns(&bytes, format);
    }
}
