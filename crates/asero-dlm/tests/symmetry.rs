//! A symmetric wing modelled whole (both halves as panels, no image) against its right half
//! with the symmetric or antisymmetric image: the same pressures on the right half.

mod common;
use asero_dlm::{Division, Flow, Lattice, Mat, Symmetry, aic, c64, pressures};
use common::{half_wing, mirror};

#[test]
fn whole_wing_equals_half_wing_with_image() {
    // A swept, tapered half with non-uniform spanwise boxes, and its mirror image.
    let right =
        half_wing(3.0, 1.2, 0.5, 0.6, Division::Fractions(vec![0.0, 0.15, 0.35, 0.6, 0.8, 1.0]), Division::Cosine(4));
    let left = mirror(&right);
    let half = Lattice::new(std::slice::from_ref(&right)).unwrap();
    let whole = Lattice::new(&[left, right]).unwrap();
    let n = half.len();
    assert_eq!(whole.len(), 2 * n);
    // Map each right-half box of the whole model to its half-model index (same order),
    // and find each box's mirror in the left half by its collocation point.
    let right_range = whole.panel_ranges[1].clone();
    let mirror_of = |j: usize| -> usize {
        let p = whole.boxes[j].collocation;
        (0..whole.len())
            .find(|&m| {
                let q = whole.boxes[m].collocation;
                (q[0] - p[0]).abs() < 1e-12 && (q[1] + p[1]).abs() < 1e-12
            })
            .expect("every box has a mirror")
    };
    for (mach, k) in [(0.0, 0.0), (0.5, 0.4), (0.8, 1.2)] {
        for (sym, sign) in [(Symmetry::Symmetric, 1.0), (Symmetry::Antisymmetric, -1.0)] {
            let flow_half = Flow { mach, symmetry: sym, reference_semichord: 0.6 };
            let flow_whole = Flow { symmetry: Symmetry::None, ..flow_half };
            // A normalwash on the right half, extended with the parity to the left half.
            let w_half = Mat::<c64>::from_fn(n, 1, |i, _| {
                let b = &half.boxes[i];
                c64::new(1.0 + 0.3 * b.collocation[1], -0.2 * b.collocation[0])
            });
            let mut w_whole = Mat::<c64>::zeros(2 * n, 1);
            for (i, j) in right_range.clone().enumerate() {
                w_whole[(j, 0)] = w_half[(i, 0)];
                w_whole[(mirror_of(j), 0)] = w_half[(i, 0)] * sign;
            }
            let p_half = pressures(&aic(&half, &flow_half, k).unwrap(), w_half.as_ref()).unwrap();
            let p_whole = pressures(&aic(&whole, &flow_whole, k).unwrap(), w_whole.as_ref()).unwrap();
            let scale = (0..n).map(|i| p_half[(i, 0)].norm()).fold(0.0, f64::max);
            for (i, j) in right_range.clone().enumerate() {
                let d = (p_half[(i, 0)] - p_whole[(j, 0)]).norm();
                // Round-off: the two models sum the same terms in a different order and
                // factorize matrices of different size (condition number ~1e2).
                assert!(d < 1e-11 * scale, "M {mach} k {k} {sym:?} box {i}: {} vs {}", p_half[(i, 0)], p_whole[(j, 0)]);
                // And the left half carries the mirrored pressures.
                let dm = (p_whole[(mirror_of(j), 0)] - p_whole[(j, 0)] * sign).norm();
                assert!(dm < 1e-11 * scale);
            }
        }
    }
}
