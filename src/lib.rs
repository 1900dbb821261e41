//! geartwin: a 3-D contact multibody simulator for spur-gear test rigs.
//!
//! Layers (see DESIGN.md): `scene` loads a rig description into a typed `Rig`;
//! `gear` is the procedural geometry; `stiffness` the analytic mesh stiffness;
//! `lumped` and `solve` the lumped-parameter dynamics; `record` and `signal`
//! recordings and their analysis; `motion` the bodies' poses over a run;
//! `log` the rerun logger and headless renderer (features `rerun`, `render`);
//! `app` the CLI's commands.

pub mod app;
pub mod atomic;
pub mod contact;
pub mod diagnose;
pub mod gear;
pub mod log;
pub mod lumped;
pub mod motion;
pub mod plot;
pub mod record;
pub mod scene;
pub mod signal;
pub mod solve;
pub mod stiffness;
pub mod update;
