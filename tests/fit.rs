//! The dense-path fit (proofs/fit.md).

mod common;

use common::dense;

/// The generators' cases, drawn once, for a look by hand.
#[allow(dead_code)]
fn sample() -> Vec<dense::DenseCase> {
    use proptest::strategy::{Strategy, ValueTree};
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    (0..20)
        .map(|_| {
            dense::dense_case()
                .new_tree(&mut runner)
                .expect("a case")
                .current()
        })
        .collect()
}
