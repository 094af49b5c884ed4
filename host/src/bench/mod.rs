//! `mortar bench`: what the sandbox costs, measured (never asserted by a test). The
//! sandbox's own figures ([`measure`]), and side by side with the same programs run
//! without it ([`compare`], with native stubs from [`stubs`]).

pub mod compare;
pub mod measure;
pub mod stats;
pub mod stubs;
