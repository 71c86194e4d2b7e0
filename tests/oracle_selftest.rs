//! The oracle of the accuracy tests checked on its own (proofs/circle-map.md §5).

mod common;

use common::oracle;

/// Checks proofs/circle-map.md §5: the oracle's literal β form of b1 agrees with the
/// independent m form to 1e-30 at its working precision, tiny β included.
#[test]
fn oracle_forms_agree() {
    oracle::oracle_forms_agree();
}

/// Checks proofs/circle-map.md §5: the oracle reproduces hand-checked values and values
/// computed with mpmath at 1,500 digits.
#[test]
fn oracle_matches_known_values() {
    oracle::oracle_matches_known_values();
}

/// Checks proofs/circle-map.md §5: the oracle's conversion back to f64 rounds to nearest, ties to
/// even, subnormals and overflow included.
#[test]
fn oracle_rounds_to_f64_correctly() {
    oracle::f64_conversion_is_exact_and_correctly_rounded();
}
