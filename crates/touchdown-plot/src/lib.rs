//! Every chart touchdown draws, as SVG strings. [`chart`] renders line charts from plain
//! [`chart::Chart`]s (curves of points, labels, event markers); [`raster`] renders charts whose
//! cells or dots are one embedded image under vector axes, with a colour bar; [`runs`] says
//! what is plotted of a run's samples (time plots, load-stroke, spin-up); [`study`] plots a
//! design study from its results file. Nothing here knows a front end's types: the command
//! and the Python package call the same functions. Errors are messages (`String`).

pub mod chart;
mod envelope;
pub mod raster;
pub mod runs;
pub mod study;
pub mod ticks;

pub use chart::{Chart, Curve, REFERENCE_CURVE, render, thin};
