//! Byte-level robustness of the OUTPUT4 reader, the stable-toolchain companion of the
//! `op4_ascii` and `op4_binary` fuzz targets (`docs/fuzzing.md`): arbitrary bytes, and the
//! fixtures of `fixtures/op4/` with bytes flipped, inserted, deleted or overwritten by
//! telling integers, through `op4::read`, `read_ascii` and `read_binary` must give `Ok` or
//! `Err`, never a panic; what is read keeps the reader's promises.

use asero_io::op4::{self, Op4Data, Op4Matrix};
use asero_io::{ImportNames, import_op4};
use proptest::prelude::*;

/// The OUTPUT4 fixtures: ASCII (HA145B, pyNastran, pyYeti) and binary of both byte orders.
const FIXTURES: [&[u8]; 7] = [
    include_bytes!("../../../fixtures/op4/ha145b.op4"),
    include_bytes!("../../../fixtures/op4/pynastran_ascii_single.op4"),
    include_bytes!("../../../fixtures/op4/pyyeti_ascii_bigmat.op4"),
    include_bytes!("../../../fixtures/op4/pyyeti_ascii_nonbigmat.op4"),
    include_bytes!("../../../fixtures/op4/pyyeti_be_dense.op4"),
    include_bytes!("../../../fixtures/op4/pyyeti_be_nonbigmat.op4"),
    include_bytes!("../../../fixtures/op4/pyyeti_le_bigmat.op4"),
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
    /// Overwrite the 4 bytes at a multiple of 4 (a binary file's words) with an integer, in
    /// either byte order: sizes, column numbers, word counts and record markers.
    Word(usize, i32, bool),
}

fn edit() -> impl Strategy<Value = Edit> {
    let word = prop_oneof![
        prop::sample::select(vec![0, 1, -1, 2, 4, 24, 65536, 65537, i32::MAX, i32::MIN, 1 << 20]),
        any::<i32>()
    ];
    prop_oneof![
        (any::<usize>(), 1u8..).prop_map(|(p, m)| Edit::Flip(p, m)),
        (any::<usize>(), prop_oneof![any::<u8>(), prop::sample::select(b" 0123456789-+.EDN\n".to_vec())])
            .prop_map(|(p, b)| Edit::Insert(p, b)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), word, any::<bool>()).prop_map(|(p, w, big)| Edit::Word(p, w, big)),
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
            Edit::Word(p, w, big) if len >= 4 => {
                let at = (p % (len / 4)) * 4;
                bytes[at..at + 4].copy_from_slice(&if big { w.to_be_bytes() } else { w.to_le_bytes() });
            }
            _ => {}
        }
    }
}

/// What every read that succeeds promises: `nrows · ncols` finite values per matrix, and
/// no more entries in all than the file's size allows (`op4::max_file_entries`).
fn check_matrices(matrices: &[Op4Matrix], file_len: usize) {
    let mut total = 0usize;
    for m in matrices {
        let (len, finite) = match &m.data {
            Op4Data::Real(v) => (v.len(), v.iter().all(|x| x.is_finite())),
            Op4Data::Complex(v) => (v.len(), v.iter().all(|z| z.re.is_finite() && z.im.is_finite())),
        };
        assert_eq!(Some(len), m.nrows.checked_mul(m.ncols), "matrix {}", m.name);
        assert!(finite, "matrix {}: non-finite entries are errors", m.name);
        total += len;
    }
    assert!(total <= op4::max_file_entries(file_len), "{total} entries from {file_len} bytes");
}

/// Every reader on `bytes` returns; what they read is checked and, when there are at
/// least two matrices, imported as `asero import-op4` would (first as mass, second as
/// stiffness, last as the aerodynamics), which must return too.
fn read_returns(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    for matrices in [op4::read(bytes), op4::read_binary(bytes), op4::read_ascii(&text)].into_iter().flatten() {
        check_matrices(&matrices, bytes.len().max(text.len()));
        if let [mass, stiffness, .., aero] = matrices.as_slice() {
            let names = ImportNames {
                mass: mass.name.clone(),
                stiffness: stiffness.name.clone(),
                damping: None,
                aero: aero.name.clone(),
            };
            let n_k = aero.ncols.checked_div(mass.nrows).unwrap_or(1).clamp(1, 64);
            let k: Vec<f64> = (0..n_k).map(|l| 0.05 * l as f64).collect();
            let _ = import_op4(&matrices, &names, &k, 1.0, 0.5);
        }
    }
}

/// The mutations start from files that read.
#[test]
fn the_fixtures_the_mutations_start_from_read() {
    for (i, bytes) in FIXTURES.iter().enumerate() {
        let matrices = op4::read(bytes).unwrap_or_else(|e| panic!("fixture {i}: {e}"));
        assert!(!matrices.is_empty(), "fixture {i}");
        check_matrices(&matrices, bytes.len());
    }
}

proptest! {
    // 2048 cases each: the fixtures are at most 26 kB and a read (or its error) takes well
    // under a millisecond in a debug build, so a property takes a fraction of a second and
    // CI stays fast; the fuzz targets run millions of inputs for the same property.
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// Arbitrary bytes, and arbitrary bytes behind a binary header record's marker (so
    /// that the binary reader gets past its first check).
    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512), marker in any::<bool>()) {
        let mut bytes = bytes;
        if marker {
            bytes.splice(0..0, 24i32.to_le_bytes());
        }
        read_returns(&bytes);
    }

    /// A fixture with 1 to 8 edits.
    #[test]
    fn mutated_fixtures_never_panic(which in 0..FIXTURES.len(), edits in prop::collection::vec(edit(), 1..8)) {
        let mut bytes = FIXTURES[which].to_vec();
        apply(&mut bytes, &edits);
        read_returns(&bytes);
    }
}
