//! kdcap's whole-pipeline criterion benchmarks (`cargo bench -p kdcap-benches`); the
//! measured work lives in `kdcap-bench`, shared with `kdcap bench`. This library is empty.
