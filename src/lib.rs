//! slewsway: a payload swinging on its cable while a crane boom slews.
//!
//! The library is layered so that data flows one way:
//! parameters → simulation → (scene → pixels).
//!
//! * [`physics`]: the paper's linear solution and the exact nonlinear model;
//!   nothing graphical.
//! * [`sim`]: runs a model over an exact time grid.
//! * [`scenario`]: presets and scenario files (TOML), with overrides.
//! * [`scene`]: the simulation as a plain scene description for the renderer.
//! * [`render`]: the wgpu renderer (scene description → pixels), headless or in a window.
//! * [`cli`]: the command line.
//! * [`app`]: the desktop app (eframe), wiring the simulation, the renderer and [`ui`].
//! * [`ui`]: the egui panels: sidebar, time bar, plots, the 3D viewport widget.
//! * [`share`]: the state as URL query parameters (the web app's links).
//! * `web` (wasm32 only): the browser entry point, `web/index.html`'s canvas.

pub mod app;
pub mod cli;
pub mod physics;
pub mod render;
pub mod scenario;
pub mod scene;
pub mod share;
pub mod sim;
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
