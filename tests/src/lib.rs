//! Cross-crate tests, fixtures and benchmarks of the workspace. The library holds what the
//! tests and the tools of this package share: [`doc_copies`], the marked copies of generated
//! files in the documentation.
pub mod doc_copies;
