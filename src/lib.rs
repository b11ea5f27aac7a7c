//! slewsway: a payload swinging on its cable while a crane boom slews.
//!
//! One core and three front ends; data flows one way:
//! parameters → simulation → scene → pixels. `ARCHITECTURE.md` is the map.
//!
//! The core (no front end, no egui):
//! * [`physics`]: the paper's linear solution and the exact nonlinear model;
//!   nothing graphical.
//! * [`sim`]: runs a model over an exact time grid; the recorded history.
//! * [`scenario`]: presets and scenario files, and the parameter table
//!   ([`scenario::table`]) every front end reads.
//! * [`settings`]: the display settings and what a front end starts the app with.
//! * [`report`]: the derived constants and the CSV rows.
//! * [`jobs`]: the commands' work (`simulate`, `info`, `shaping`, `sweep`)
//!   from a request, for every front end.
//! * [`share`]: the state as URL query parameters (links).
//! * [`choices`], [`palette`], [`format`]: the display choices, the models'
//!   colours, numbers as text; leaves that everything may use.
//! * [`scene`]: the simulation as a plain scene description for the renderer.
//! * [`render`]: the wgpu renderer (scene description → pixels), headless or in a window.
//! * [`picture`]: a run recorded and drawn off-screen (the headless renderer's pictures).
//!
//! Over the core:
//! * [`ui`]: the egui panels: sidebar, time bar, plots, the 3D viewport and its GPU bridge.
//! * [`app`]: the desktop app (eframe), wiring the core and [`ui`].
//! * Front ends: [`cli`] (the command line), `web` (wasm32 only: the browser
//!   entry point, `web/index.html`'s canvas), and `main.rs`.

pub mod app;
pub mod choices;
pub mod cli;
pub mod format;
pub mod jobs;
pub mod palette;
pub mod physics;
pub mod picture;
pub mod render;
pub mod report;
pub mod scenario;
pub mod scene;
pub mod settings;
pub mod share;
pub mod sim;
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
