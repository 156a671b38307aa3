//! Every integration test in one crate, so that the library links once natively and
//! once in WASM instead of once per file. Each module is one former `tests/*.rs`
//! file, run natively and under `wasm-pack test --node` unless it says otherwise;
//! `cargo test --release --test suite golden::` runs one of them.

mod behaviour;
mod catalog;
mod claims;
mod cli;
mod config;
mod determinism;
mod digital;
mod ensemble;
mod golden;
mod job_array;
mod lesson;
mod look_for;
mod nlink;
mod physics;
mod pieces;
mod properties;
mod scale;
mod sweep;
mod vessel;
mod wasm_api;
