//! Modulation analysis (stub: being written).
