//! Hostile input (issue 13): the cases a fuzzing campaign found, each kept as a regression test run
//! against the real binary (FIFOs, devices, planted symlinks, huge names and lists, overflowing values).

mod cases;
mod support;
