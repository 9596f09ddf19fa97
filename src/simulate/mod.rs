//! A simulated hand-held rotating-head laser scanner with ground truth (thesis §5.1.2).
//!
//! (Placeholder.)
