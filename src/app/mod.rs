//! The CLI's commands as library functions: `main.rs` only parses arguments and
//! prints; each command here loads its inputs, calls the pure modules and writes
//! its outputs atomically.

pub mod compare;
pub mod demo;
pub mod diagnose;
pub mod diagnose_train;
pub mod indicators;
pub mod mesh;
pub mod render;
pub mod simulate;
pub mod tvms;
pub mod update;
pub mod update_train;
