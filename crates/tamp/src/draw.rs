//! Pictures (placeholder while building).
