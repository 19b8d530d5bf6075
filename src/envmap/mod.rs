//! Polarized environment maps (Appendix E): Stokes images over a spherical mapping, expressed
//! in a frame field, and frame-free resampling between mappings.

pub mod image;

pub use image::{ImageError, StokesImage};
