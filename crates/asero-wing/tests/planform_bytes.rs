//! Byte-level robustness of the planform parser, the stable-toolchain companion of the
//! `planform` fuzz target (`docs/fuzzing.md`): arbitrary bytes, and the default planform
//! with bytes flipped, inserted and deleted, through `Planform::parse` in RON and JSON
//! must give `Ok` or `Err`, never a panic. (The parse is the schema; the content checks
//! run in `build`, which is not exercised here.)

use asero_model::Format;
use asero_wing::{FIGHTER_WING_PLANFORM, Planform};
use proptest::prelude::*;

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

fn edit() -> impl Strategy<Value = Edit> {
    let byte = prop_oneof![any::<u8>(), prop::sample::select(b"[](){},:\"-+.eE0123456789 \nNaNinf/*".to_vec())];
    prop_oneof![
        (any::<usize>(), 1u8..).prop_map(|(p, m)| Edit::Flip(p, m)),
        (any::<usize>(), byte).prop_map(|(p, b)| Edit::Insert(p, b)),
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

/// Parses `bytes` (invalid UTF-8 replaced) in `format`: returning at all is the property;
/// an accepted planform must also write and read back (the schema's round trip), up to
/// NaN, which RON reads and which is unequal to itself (build rejects it).
fn parse_returns(bytes: &[u8], format: Format) {
    let text = String::from_utf8_lossy(bytes);
    if let Ok(p) = Planform::parse(&text, format) {
        let again = p.to_string_as(format);
        let back = Planform::parse(&again, format).expect("a planform's own text reads back");
        assert_eq!(back.to_string_as(format), again, "{format:?} round trip");
    }
}

/// The default planform (in RON) as JSON too, so that both formats start from a whole file.
fn fixtures() -> [(Vec<u8>, Format); 2] {
    let p = Planform::parse(FIGHTER_WING_PLANFORM, Format::Ron).expect("the default planform parses");
    [
        (FIGHTER_WING_PLANFORM.as_bytes().to_vec(), Format::Ron),
        (p.to_string_as(Format::Json).into_bytes(), Format::Json),
    ]
}

proptest! {
    // 2048 cases each: the planform is 2.4 kB and parses in well under a millisecond in a
    // debug build, so a property takes a fraction of a second; the fuzz target runs
    // millions of inputs for the same property.
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// Arbitrary bytes, in both formats.
    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        parse_returns(&bytes, Format::Ron);
        parse_returns(&bytes, Format::Json);
    }

    /// The default planform with 1 to 8 edits, in RON and in JSON.
    #[test]
    fn mutated_planform_never_panics(json in any::<bool>(), edits in prop::collection::vec(edit(), 1..8)) {
        let (mut bytes, format) = fixtures()[usize::from(json)].clone();
        apply(&mut bytes, &edits);
        parse_returns(&bytes, format);
    }
}
