//! tension
